//! One writer per run directory: a second `run` (even with `--force`) or a
//! `resume` while a run is going is refused with the holder's pid and
//! command, and the first run's outputs stay whole; a lock left by a killed
//! run is taken over.

mod support;

use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use support::binary::{BIN, arg, failed_with, scree, scree_ok, stderr, tmpdir, write};
use support::scenarios;

/// `scree run` of the box scenario for `duration` s into `out`, started.
fn spawn_run(sc: &std::path::Path, out: &std::path::Path, duration: f64) -> Child {
    Command::new(BIN)
        .args(["run", arg(sc), "--out", arg(out), "-q", "--threads", "1"])
        .args(["--set", &format!("run.duration={duration}")])
        .args(["--set", "output.frame_interval=0.5"])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap()
}

/// Waits until the run has written its first series row (it holds the lock
/// from before its first file).
fn wait_started(out: &std::path::Path) {
    let t0 = Instant::now();
    while std::fs::read_to_string(out.join("series.csv")).map_or(true, |s| s.lines().count() < 2) {
        assert!(
            t0.elapsed() < Duration::from_secs(60),
            "the run did not start"
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

#[test]
fn a_second_writer_is_refused_while_a_run_is_going() {
    let d = tmpdir("lock", "second");
    let sc = write(&d, "box.toml", scenarios::BOX);
    let out = d.join("run");
    let mut first = spawn_run(&sc, &out, 6.0);
    wait_started(&out);
    let pid = first.id().to_string();
    for args in [
        vec!["run", arg(&sc), "--out", arg(&out), "--force", "-q"],
        vec!["resume", arg(&out), "-q"],
    ] {
        let o = scree(&args);
        let e = failed_with(&o, 2);
        assert!(
            e.contains("is in use") && e.contains(&format!("pid {pid}")) && e.contains("scree"),
            "{args:?}: {e}"
        );
        assert!(e.contains(&out.display().to_string()), "{e}");
    }
    assert!(first.wait().unwrap().success());
    // the first run's outputs are its own and whole
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).unwrap()).unwrap();
    let series = std::fs::read_to_string(out.join("series.csv")).unwrap();
    let last_time: f64 = series
        .lines()
        .last()
        .unwrap()
        .split(',')
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert_eq!(
        summary["steps"].as_u64().unwrap(),
        (last_time / 2e-5).round() as u64
    );
    assert_eq!(last_time, 6.0);
    // and the directory takes a new writer once it is free
    scree_ok(&[
        "run",
        arg(&sc),
        "--out",
        arg(&out),
        "--force",
        "-q",
        "--set",
        "run.duration=0.01",
    ]);
}

#[test]
fn a_lock_left_by_a_killed_run_is_taken_over() {
    let d = tmpdir("lock", "stale");
    let sc = write(
        &d,
        "box.toml",
        &scenarios::box_with(&[("[output]", "[checkpoint]\ninterval = 0.2\n\n[output]")]),
    );
    let out = d.join("run");
    let mut first = spawn_run(&sc, &out, 30.0);
    wait_started(&out);
    // a checkpoint to resume from
    let t0 = Instant::now();
    let written = |dir: &std::path::Path| {
        std::fs::read_dir(dir).is_ok_and(|r| {
            r.flatten()
                .any(|e| e.file_name().to_string_lossy().ends_with(".bin"))
        })
    };
    while !written(&out.join("checkpoints")) {
        assert!(t0.elapsed() < Duration::from_secs(60), "no checkpoint");
        std::thread::sleep(Duration::from_millis(20));
    }
    let pid = first.id().to_string();
    first.kill().unwrap();
    first.wait().unwrap();
    let o = scree_ok(&["resume", arg(&out), "-q", "--until", "0.5"]);
    let e = stderr(&o);
    assert!(
        e.contains("taking over the lock") && e.contains(&format!("pid {pid}")),
        "{e}"
    );
    // a normal end leaves nothing to take over
    let o = scree_ok(&["resume", arg(&out), "-q", "--until", "0.6"]);
    assert!(!stderr(&o).contains("taking over"), "{}", stderr(&o));
}
