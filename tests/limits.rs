//! Limits on what a command takes in: files that are not regular files,
//! step counts that do not fit, thread counts beyond the cores, and a
//! resume whose rest would not fit on the disk.
//!
//! Facts checked: a FIFO given as scenario, as mesh or as `--from`, or
//! met as a run directory's `series.csv` or `scenario.toml`, and
//! `/dev/zero` as scenario, are refused with exit status 2 and a message
//! naming the file and its kind (each child is killed after 30 s, so that
//! a hang fails the test instead of stalling it); a `run.duration` of
//! 1e15 or 1e300 s, or `resume --until 1e300`, is refused naming
//! `run.duration` (or `--until`), `run.dt` and the values, before
//! anything is written; `--threads` of 0 or 100000, `bench --threads` and
//! `reproduce --jobs` beyond the cap are refused with the cap, `run`
//! creating no output directory and `resume` leaving the run directory
//! byte-identical; `resume --until 1e9` needs petabytes and is refused by
//! the disk guard, naming `--until` and `--allow-large`.

mod support;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};
use support::binary::{BIN, arg, failed_with, scree_ok, tmpdir, write};
use support::scenarios::{BOX, box_with};

/// Runs `scree ARGS...`, killed after 30 s: a hang is a failure.
fn scree_bounded(args: &[&str]) -> Output {
    let mut child = Command::new(BIN)
        .args(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("scree starts");
    let start = Instant::now();
    while child.try_wait().unwrap().is_none() {
        if start.elapsed() > Duration::from_secs(30) {
            let _ = child.kill();
            let o = child.wait_with_output().unwrap();
            panic!("scree {args:?} hangs: {o:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    child.wait_with_output().unwrap()
}

/// Asserts exit status 2 and that stderr holds every needle.
fn refused(args: &[&str], needles: &[&str]) {
    let o = scree_bounded(args);
    let e = failed_with(&o, 2);
    for n in needles {
        assert!(e.contains(n), "scree {args:?}: missing {n:?} in {e}");
    }
}

fn mkfifo(p: &Path) {
    let c = std::ffi::CString::new(p.to_str().unwrap()).unwrap();
    // SAFETY: a NUL-terminated path
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0, "{p:?}");
}

/// Every file under `dir` with its bytes.
fn snapshot(dir: &Path) -> BTreeMap<PathBuf, Vec<u8>> {
    let mut out = BTreeMap::new();
    let mut todo = vec![dir.to_path_buf()];
    while let Some(d) = todo.pop() {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                todo.push(p);
            } else {
                out.insert(p.clone(), std::fs::read(&p).unwrap());
            }
        }
    }
    out
}

/// A finished run of the box scenario in `d/run` (1,000 steps of 40 particles).
fn finished_run(d: &Path) -> PathBuf {
    let sc = write(d, "box.toml", BOX);
    let run = d.join("run");
    scree_ok(&["run", arg(&sc), "--out", arg(&run), "-q"]);
    run
}

/// A copy of the run directory `from` as `to`.
fn copy_run(from: &Path, to: &Path) {
    for (p, bytes) in snapshot(from) {
        let q = to.join(p.strip_prefix(from).unwrap());
        std::fs::create_dir_all(q.parent().unwrap()).unwrap();
        std::fs::write(q, bytes).unwrap();
    }
}

#[test]
fn files_that_are_not_regular_are_refused_at_once() {
    let d = tmpdir("limits", "fifo");
    let fifo = d.join("pipe.toml");
    mkfifo(&fifo);
    let out = d.join("out");
    for cmd in ["check", "run"] {
        let mut args = vec![cmd, arg(&fifo)];
        if cmd == "run" {
            args.extend(["--out", arg(&out)]);
        }
        refused(
            &args,
            &[arg(&fifo), "a FIFO (named pipe), not a regular file"],
        );
        refused(
            &[cmd, "/dev/zero", "--out", arg(&out)][..if cmd == "run" { 4 } else { 2 }],
            &["/dev/zero", "a character device, not a regular file"],
        );
    }
    assert!(!out.exists(), "run wrote {out:?}");

    let mesh = d.join("pipe.stl");
    mkfifo(&mesh);
    let walls = format!(
        "[[walls]]\nname = \"bin\"\nkind = \"mesh\"\nfile = \"{}\"\n\n[[walls]]\nname = \"floor\"",
        mesh.display()
    );
    let sc = write(
        &d,
        "mesh.toml",
        &box_with(&[("[[walls]]\nname = \"floor\"", &walls)]),
    );
    refused(&["check", arg(&sc)], &[arg(&mesh), "a FIFO (named pipe)"]);

    let run = finished_run(&d);
    let ck = d.join("pipe.bin");
    mkfifo(&ck);
    refused(
        &["resume", arg(&run), "--from", arg(&ck), "--until", "0.03"],
        &[arg(&ck), "a FIFO (named pipe)"],
    );
    for name in ["series.csv", "scenario.toml"] {
        let copy = d.join(format!("copy-{name}"));
        copy_run(&run, &copy);
        let file = copy.join(name);
        std::fs::remove_file(&file).unwrap();
        mkfifo(&file);
        refused(
            &["resume", arg(&copy), "--until", "0.03"],
            &[arg(&file), "a FIFO (named pipe)"],
        );
    }
    let copy = d.join("copy-analyze");
    copy_run(&run, &copy);
    std::fs::remove_file(copy.join("series.csv")).unwrap();
    mkfifo(&copy.join("series.csv"));
    let o = scree_bounded(&["analyze", arg(&copy)]);
    assert!(!o.status.success(), "{o:?}");
}

#[test]
fn step_counts_that_do_not_fit_are_refused_with_the_keys() {
    let d = tmpdir("limits", "steps");
    let sc = write(&d, "box.toml", BOX);
    let out = d.join("out");
    for (duration, steps) in [("1e15", "5.0000e19"), ("1e300", "5.0000e304")] {
        let set = format!("run.duration={duration}");
        for cmd in ["check", "run"] {
            let mut args = vec![cmd, arg(&sc), "--set", &set];
            if cmd == "run" {
                args.extend(["--out", arg(&out)]);
            }
            refused(
                &args,
                &[
                    "`run.duration`",
                    &format!("value {duration} s is {steps} steps of run.dt = 2e-5 s"),
                    "at most 2^53 = 9007199254740992 steps",
                ],
            );
        }
    }
    assert!(!out.exists(), "run wrote {out:?}");

    let run = finished_run(&d);
    let before = snapshot(&run);
    refused(
        &["resume", arg(&run), "--until", "1e300"],
        &[
            "--until 1e300 s: 5.0000e304 steps of run.dt = 2e-5 s",
            "2^53",
        ],
    );
    // the disk guard: 1e11 frames of the rest of the run
    refused(
        &["resume", arg(&run), "--until", "1e9"],
        &[
            "the outputs need about",
            "resume to an earlier --until (now 1000000000 s)",
            "--allow-large",
        ],
    );
    assert!(snapshot(&run) == before, "a refused resume changed {run:?}");
}

#[test]
fn thread_counts_beyond_the_cap_are_refused_before_anything_is_written() {
    let d = tmpdir("limits", "threads");
    let sc = write(&d, "box.toml", BOX);
    let out = d.join("out");
    let cores = std::thread::available_parallelism().unwrap().get();
    let cap = format!(
        "allowed 1 to {} (4 per core of the {cores} cores",
        4 * cores
    );
    for n in ["0", "100000"] {
        refused(
            &["run", arg(&sc), "--out", arg(&out), "--threads", n],
            &[&format!("--threads {n}: "), &cap],
        );
    }
    assert!(!out.exists(), "run wrote {out:?}");
    let run = finished_run(&d);
    let before = snapshot(&run);
    refused(
        &[
            "resume",
            arg(&run),
            "--until",
            "0.03",
            "--threads",
            "100000",
        ],
        &["--threads 100000: ", &cap],
    );
    assert!(snapshot(&run) == before, "a refused resume changed {run:?}");
    refused(
        &["bench", "--case", "drum", "--threads", "1,100000"],
        &["--threads 100000: ", &cap],
    );
    let rep = d.join("rep");
    refused(
        &[
            "reproduce",
            "drum-60",
            "--out",
            arg(&rep),
            "--jobs",
            "100000",
        ],
        &["--jobs 100000: ", &cap],
    );
    assert!(!rep.exists(), "reproduce wrote {rep:?}");
}
