//! Trusting a long run: checkpoints and exact resume, stopping on signals,
//! surviving SIGKILL at any moment with only complete files, blow-up
//! detection, unwritable outputs, and nothing written outside the run dir.
//!
//! Facts checked: a run split by a checkpoint and resumed on another thread
//! count gives byte-identical outputs and checkpoints (torn rows and stale
//! frames after the checkpoint dropped; two checkpoints kept); damaged,
//! truncated and edited checkpoints are refused with the reason and the
//! older checkpoint or differing key named; SIGTERM/SIGINT stop with a
//! checkpoint, the advice and 143/130, SIGKILL at random moments leaves only
//! complete files, and both resume exactly; a huge dt blows up with the
//! step, the particle, the cause and one inspection checkpoint; an injected
//! NaN is caught within one scan interval and named; an impact too fast
//! for the stiffness is named as such with the stiffness that would hold
//! it, not blamed on dt; an unwritable output
//! is a clear error and a full disk keeps the old checkpoint.

mod support;

use scree::checkpoint::{self, Checkpoint};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::time::{Duration, Instant};
use support::binary::{BIN, arg, failed_with, scree, scree_ok, stderr, write};

fn tmpdir(tag: &str) -> PathBuf {
    support::binary::tmpdir("trust", tag)
}

/// Spheres falling into a corner between a floor and a slanted side wall,
/// with the paper's full law (friction, EPSD rolling, twisting) and the
/// energy audit, whose sums a resume must carry.
fn scenario(count: u32, duration: f64) -> String {
    format!(
        r#"[run]
duration = {duration}
dt = 1e-4

[contact]
kn = 6.0e2
ks = 2.0e2
eta_r = 0.5

[contact.pp]
restitution = 0.5
mu_s = 0.5
mu_r = 0.1
mu_t = 0.1

[contact.wp]
restitution = 0.5
mu_s = 0.5
mu_r = 0.1

[output]
series_interval = 0.01
frame_interval = 0.05
energy_audit = true

[checkpoint]
interval = 0.1

[[particles]]
count = {count}
density = 2500.0
radius = {{ distribution = "uniform", min = 0.004, max = 0.005 }}
region = {{ kind = "box", min = [0.0, 0.0, 0.0], max = [0.06, 0.06, 0.2] }}

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[walls]]
name = "side"
kind = "plane"
point = [-0.01, 0.0, 0.0]
normal = [1.0, 0.3, 0.2]
"#
    )
}

/// Every output file of `dir` byte for byte equal to `reference`'s (summary and checkpoints aside).
fn assert_same_outputs(reference: &Path, dir: &Path) {
    for f in ["series.csv", "particles.pvd", "walls.pvd"] {
        let (a, b) = (
            std::fs::read(reference.join(f)).unwrap(),
            std::fs::read(dir.join(f)).unwrap(),
        );
        assert!(a == b, "{f} differs between {reference:?} and {dir:?}");
    }
    let mut names: Vec<_> = std::fs::read_dir(reference.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    names.sort();
    let mut other: Vec<_> = std::fs::read_dir(dir.join("frames"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    other.sort();
    assert_eq!(names, other, "frame files");
    for n in names {
        let a = std::fs::read(reference.join("frames").join(&n)).unwrap();
        let b = std::fs::read(dir.join("frames").join(&n)).unwrap();
        assert!(a == b, "frame {n:?} differs");
    }
}

fn newest_checkpoint(dir: &Path) -> Checkpoint {
    let list = checkpoint::list(&checkpoint::dir_of(dir));
    Checkpoint::read(&list[0].1).unwrap()
}

#[test]
fn resume_is_bit_identical_and_drops_rows_after_the_checkpoint() {
    let d = tmpdir("resume");
    let sc = write(&d, "s.toml", &scenario(80, 1.0));
    let (a, b) = (d.join("straight"), d.join("split"));
    scree_ok(&["run", arg(&sc), "--out", arg(&a), "--threads", "2", "-q"]);
    scree_ok(&[
        "run",
        arg(&sc),
        "--out",
        arg(&b),
        "--threads",
        "1",
        "-q",
        "--set",
        "run.duration=0.5",
    ]);
    assert!(b.join("scenario.toml").is_file());
    // what a crash after the checkpoint leaves: later rows (one torn), a later frame
    let mut csv = std::fs::read_to_string(b.join("series.csv")).unwrap();
    csv.push_str("0.51,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18,19,20,21\n0.52,1,2");
    std::fs::write(b.join("series.csv"), csv).unwrap();
    std::fs::write(b.join("frames/particles_000099.vtu"), "stale").unwrap();
    scree_ok(&["resume", arg(&b), "--until", "1.0", "--threads", "2", "-q"]);
    assert_same_outputs(&a, &b);
    let (ca, cb) = (newest_checkpoint(&a), newest_checkpoint(&b));
    assert_eq!(ca.meta.step, 10_000);
    assert_eq!(ca.body.particles, cb.body.particles);
    assert_eq!(ca.body.pair_hist, cb.body.pair_hist);
    assert_eq!(ca.body.wall_hist, cb.body.wall_hist);
    assert_eq!(ca.body.last, cb.body.last);
    assert!(!ca.body.pair_hist.is_empty() && !ca.body.wall_hist.is_empty());
    // only the newest two regular checkpoints are kept
    assert_eq!(checkpoint::list(&checkpoint::dir_of(&a)).len(), 2);
}

#[test]
fn damaged_foreign_and_edited_checkpoints_are_refused() {
    let d = tmpdir("refuse");
    let sc = write(&d, "s.toml", &scenario(40, 0.3));
    let run = d.join("run");
    scree_ok(&["run", arg(&sc), "--out", arg(&run), "-q"]);
    let list = checkpoint::list(&checkpoint::dir_of(&run));
    assert_eq!(list.len(), 2);
    let (newest, older) = (&list[0].1, &list[1].1);
    let good = std::fs::read(newest).unwrap();

    // a flipped byte: the checksum catches it, and the older checkpoint is offered
    let mut bad = good.clone();
    let k = bad.len() / 2;
    bad[k] ^= 0x40;
    std::fs::write(newest, &bad).unwrap();
    let o = scree(&["resume", arg(&run), "--until", "0.4", "-q"]);
    let e = failed_with(&o, 2);
    assert!(e.contains("checksum mismatch"), "{e}");
    let older_name = older.file_name().unwrap().to_str().unwrap();
    assert!(e.contains(&format!("--from {older_name}")), "{e}");

    // truncated
    std::fs::write(newest, &good[..good.len() - 7]).unwrap();
    let e = stderr(&scree(&["resume", arg(&run), "-q"]));
    assert!(e.contains("truncated") && e.contains(older_name), "{e}");

    // the offered one works
    scree_ok(&["resume", arg(&run), "--from", older_name, "-q"]);

    // an edited scenario: the differing key is named
    let text = std::fs::read_to_string(run.join("scenario.toml")).unwrap();
    std::fs::write(
        run.join("scenario.toml"),
        text.replace("kn = 600.0", "kn = 700.0"),
    )
    .unwrap();
    let o = scree(&["resume", arg(&run), "--until", "0.4", "-q"]);
    let e = failed_with(&o, 2);
    assert!(e.contains("contact.kn: checkpoint 600.0, now 700.0"), "{e}");
}

/// Checks that every file under `dir` is complete and consistent.
fn check_files(dir: &Path) {
    let csv = dir.join("series.csv");
    if let Ok(text) = std::fs::read_to_string(&csv) {
        assert!(text.is_empty() || text.ends_with('\n'), "torn last row");
        let mut lines = text.lines();
        if let Some(h) = lines.next() {
            let cols = h.split(',').count();
            for l in lines {
                let v: Vec<&str> = l.split(',').collect();
                assert_eq!(v.len(), cols, "row {l}");
                for x in v {
                    x.parse::<f64>()
                        .unwrap_or_else(|_| panic!("field {x} in {l}"));
                }
            }
        }
    }
    for pvd in ["particles.pvd", "walls.pvd"] {
        let Ok(text) = std::fs::read_to_string(dir.join(pvd)) else {
            continue;
        };
        assert!(
            text.starts_with("<?xml") && text.ends_with("</VTKFile>\n"),
            "{pvd}"
        );
        assert_eq!(text.matches("<DataSet").count(), text.matches("/>").count());
        for part in text.split("file=\"").skip(1) {
            let file = &part[..part.find('"').unwrap()];
            check_vtu(&dir.join(file));
        }
    }
    if let Ok(rd) = std::fs::read_dir(dir.join("frames")) {
        for e in rd {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "vtu") {
                check_vtu(&p);
            }
        }
    }
    for (_, p) in checkpoint::list(&checkpoint::dir_of(dir)) {
        Checkpoint::read(&p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    }
    if let Ok(t) = std::fs::read_to_string(dir.join("summary.json")) {
        serde_json::from_str::<serde_json::Value>(&t).unwrap();
    }
}

/// A VTU is complete: closing tags, and every appended array's byte count
/// and data lie inside the appended block.
fn check_vtu(p: &Path) {
    let b = std::fs::read(p).unwrap_or_else(|e| panic!("{p:?}: {e}"));
    assert!(
        b.ends_with(b"</AppendedData>\n</VTKFile>\n"),
        "{p:?} incomplete"
    );
    let tag = b"<AppendedData encoding=\"raw\">";
    let at = b
        .windows(tag.len())
        .position(|w| w == tag)
        .expect("appended block");
    let base = at + tag.len() + b[at + tag.len()..].iter().position(|&c| c == b'_').unwrap() + 1;
    let end = b.len() - b"\n  </AppendedData>\n</VTKFile>\n".len();
    let head = String::from_utf8_lossy(&b[..at]);
    let mut offsets: Vec<usize> = head
        .split("offset=\"")
        .skip(1)
        .map(|s| s[..s.find('"').unwrap()].parse().unwrap())
        .collect();
    offsets.sort();
    assert!(!offsets.is_empty());
    let mut pos = base;
    for o in offsets {
        assert_eq!(base + o, pos, "{p:?}: arrays not contiguous");
        let n = u64::from_le_bytes(b[pos..pos + 8].try_into().unwrap()) as usize;
        pos += 8 + n;
        assert!(pos <= end, "{p:?}: array past the end");
    }
    assert_eq!(pos, end, "{p:?}: appended data length");
}

/// Lists every file under `dir`, recursively.
fn all_files(dir: &Path, out: &mut Vec<PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            all_files(&p, out);
        } else {
            out.push(p);
        }
    }
}

fn wait_code(child: &mut std::process::Child) -> Option<i32> {
    child.wait().unwrap().code()
}

#[test]
fn signals_and_kills_leave_complete_files_and_resume_exactly() {
    use std::process::Stdio;
    let d = tmpdir("kill");
    let sc = write(&d, "s.toml", &scenario(150, 1.5));
    let reference = d.join("reference");
    let t0 = Instant::now();
    scree_ok(&[
        "run",
        arg(&sc),
        "--out",
        arg(&reference),
        "-q",
        "--threads",
        "1",
    ]);
    let full = t0.elapsed().as_secs_f64();
    check_files(&reference);
    let mut files = Vec::new();
    all_files(&d, &mut files);
    assert!(
        files.iter().all(|f| f.starts_with(&reference) || f == &sc),
        "{files:?}"
    );

    // SIGTERM and SIGINT: checkpoint, advice, 143 / 130, then an exact resume
    for (sig, code) in [(libc::SIGTERM, 143), (libc::SIGINT, 130)] {
        let dir = d.join(format!("signal-{sig}"));
        let child = Command::new(BIN)
            .args(["run", arg(&sc), "--out", arg(&dir), "-q", "--threads", "1"])
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_secs_f64(0.3 * full + 0.05));
        unsafe { libc::kill(child.id() as i32, sig) };
        let out = child.wait_with_output().unwrap();
        let e = String::from_utf8_lossy(&out.stderr);
        if out.status.code() == Some(0) {
            eprintln!("run finished before the signal; skipping this signal");
            continue;
        }
        assert_eq!(out.status.code(), Some(code), "{e}");
        assert!(
            e.contains(&format!("scree resume {}", dir.display())),
            "{e}"
        );
        check_files(&dir);
        scree_ok(&["resume", arg(&dir), "-q", "--threads", "2"]);
        assert_same_outputs(&reference, &dir);
    }

    // SIGKILL at seeded random moments: only complete files; resume is exact
    let mut seed: u64 = 0x5eed;
    for k in 0..4 {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        let frac = (seed >> 11) as f64 / (1u64 << 53) as f64;
        let dir = d.join(format!("kill-{k}"));
        let mut child = Command::new(BIN)
            .args(["run", arg(&sc), "--out", arg(&dir), "-q", "--threads", "1"])
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_secs_f64(frac * full));
        let _ = child.kill();
        let _ = wait_code(&mut child);
        if !dir.exists() {
            continue;
        }
        check_files(&dir);
        if checkpoint::list(&checkpoint::dir_of(&dir)).is_empty() {
            continue; // killed before the first checkpoint
        }
        let o = scree(&["resume", arg(&dir), "-q"]);
        assert!(o.status.success(), "kill {k} at {frac:.2}: {}", stderr(&o));
        assert_same_outputs(&reference, &dir);
        check_files(&dir);
    }
}

#[test]
fn huge_dt_blows_up_with_step_cause_and_inspection_files() {
    let d = tmpdir("blowup");
    let text = scenario(60, 1.0).replace("dt = 1e-4", "dt = 4e-3\nallow_large_dt = true");
    let sc = write(&d, "s.toml", &text);
    let dir = d.join("run");
    let o = scree(&["run", arg(&sc), "--out", arg(&dir), "-q"]);
    let e = failed_with(&o, 3);
    assert!(e.contains("blow-up at step "), "{e}");
    assert!(e.contains("particle"), "{e}");
    assert!(
        e.contains("dt too large: dt = 0.004 s is") && e.contains("critical time"),
        "{e}"
    );
    assert!(
        e.contains("k_n = 600 N/m") && e.contains("smallest mass"),
        "{e}"
    );
    let blow: Vec<_> = std::fs::read_dir(dir.join("checkpoints"))
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .filter(|n| n.starts_with("blowup-"))
        .collect();
    assert_eq!(blow.len(), 1, "{blow:?}");
    check_files(&dir);
}

/// A sphere at 100 m/s into a plane with `k_n = 16000 N/m` overlaps by half
/// its radius whatever dt (here 0.001 of the critical time): the spring
/// stops it only at `v sqrt(m/k_n)`, 8 radii. The blow-up names the impact,
/// its speed and the stiffness that would hold it, not dt.
#[test]
fn a_too_fast_impact_is_blamed_on_the_stiffness_not_dt() {
    let d = tmpdir("impact");
    let text = r#"[run]
duration = 0.001
dt = 1.8e-6

[contact]
kn = 16000.0
ks = 4000.0

[contact.pp]
restitution = 0.9

[contact.wp]
restitution = 0.9

[[particles]]
count = 1
density = 2500.0
velocity = [0.0, 0.0, -100.0]
radius = { distribution = "fixed", value = 0.01 }
region = { kind = "box", min = [-0.0105, -0.0105, 0.0095], max = [0.0105, 0.0105, 0.0305] }

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;
    let sc = write(&d, "s.toml", text);
    let o = scree(&["run", arg(&sc), "--out", arg(&d.join("run")), "-q"]);
    let e = failed_with(&o, 3);
    assert!(e.contains("blow-up at step "), "{e}");
    assert!(e.contains("against wall `floor`"), "{e}");
    assert!(
        e.contains("an impact too fast for the stiffness, not dt"),
        "{e}"
    );
    // the speed at first touch, worked back from the deepest overlap
    assert!(
        e.contains("closes at 9.9") || e.contains("closes at 1.0000e2 m/s"),
        "{e}"
    );
    assert!(e.contains("k_n = 16000 N/m"), "{e}");
    // v sqrt(m/k_n) = 100 sqrt(0.010472 / 16000) = 0.0809 m; the k_n that
    // holds it to 0.5 r: m (v / 0.005)^2 = 4.19e6 N/m
    assert!(e.contains("v sqrt(m*/k_n) = 8.0"), "{e}");
    assert!(e.contains("k_n >= 4.1"), "{e}");
    assert!(!e.contains("dt too large"), "{e}");
}

#[test]
fn injected_nan_is_caught_and_named() {
    use scree::driver::{Control, Failure, Plan, advance_with};
    let d = tmpdir("nan");
    let loaded = scree::scenario::Loaded::from_text("s.toml", &scenario(30, 0.01), &[]).unwrap();
    let mut sim = loaded.prepare().unwrap().sim;
    let mut out = scree::output::OutputDir::create(&d.join("run"), false, 0.1).unwrap();
    for _ in 0..5 {
        sim.step();
    }
    let k = 7;
    sim.state.particles.v[k].y = f64::NAN;
    let id = sim.state.particles.id[k];
    let ctl = Control {
        checkpoint_dir: Some(d.join("run/checkpoints")),
        ..Control::default()
    };
    let r = advance_with(&mut sim, Plan::new(&loaded), &mut out, &ctl, |_| {});
    let Err(Failure::BlowUp(m)) = r else {
        panic!("{r:?}")
    };
    assert!(m.contains(&format!("particle {id} at")), "{m}");
    assert!(m.contains("non-finite"), "{m}");
    assert!(
        sim.state.step <= 5 + 16,
        "caught within one scan interval: step {}",
        sim.state.step
    );
}

#[test]
fn unwritable_output_is_a_clear_error_and_keeps_old_checkpoints() {
    let d = tmpdir("unwritable");
    let sc = write(&d, "s.toml", &scenario(20, 0.05));
    // a path below a regular file: ENOTDIR (chmod does not stop root)
    let file = write(&d, "a_file", "");
    let o = scree(&["run", arg(&sc), "--out", arg(&file.join("out")), "-q"]);
    let e = failed_with(&o, 2);
    assert!(e.contains("cannot") && e.contains("a_file"), "{e}");

    // a full disk while writing a checkpoint: its temp file is /dev/full
    let loaded = scree::scenario::Loaded::from_text("s.toml", &scenario(20, 0.05), &[]).unwrap();
    let mut sim = loaded.prepare().unwrap().sim;
    let cdir = d.join("checkpoints");
    let state = scree::checkpoint::OutputState::default();
    let first = Checkpoint::capture(&sim, state.clone(), "");
    checkpoint::write_rotating(&cdir, &checkpoint::Snapshot::of(&sim, state.clone(), ""), 2)
        .unwrap();
    sim.step();
    let second = checkpoint::Snapshot::of(&sim, state, "");
    let target = cdir.join(checkpoint::file_name(1));
    let tmp = scree::output::atomic::tmp_path(&target);
    std::os::unix::fs::symlink("/dev/full", &tmp).unwrap();
    let e = checkpoint::write_rotating(&cdir, &second, 2).unwrap_err();
    assert_eq!(e.raw_os_error(), Some(libc::ENOSPC), "{e}");
    assert!(!target.exists());
    let list = checkpoint::list(&cdir);
    assert_eq!(list.len(), 1);
    assert_eq!(Checkpoint::read(&list[0].1).unwrap(), first);
}
