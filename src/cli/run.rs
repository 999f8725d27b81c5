//! `scree run`: the main job.

use super::RunArgs;

pub fn run(a: &RunArgs) -> i32 {
    let _ = a;
    eprintln!("not wired yet");
    1
}
