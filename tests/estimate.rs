//! Resources estimated before they are spent: a count with three zeros
//! too many is refused by `scree run` and `scree check` within 2 s, before
//! anything is placed or written, with the numbers and the key to change;
//! the disk estimate of a drum run is within 10 % of what it writes.

mod support;

use std::path::Path;
use std::time::{Duration, Instant};
use support::binary::{arg, failed_with, scree, tmpdir, write};

/// The box scenario with `count` 5 mm spheres in a 100 m box, run for 1 s.
fn huge(count: u64) -> String {
    support::scenarios::box_with(&[
        ("duration = 0.02", "duration = 1.0"),
        ("count = 40", &format!("count = {count}")),
        (
            r#"{ distribution = "uniform", min = 0.004, max = 0.005 }"#,
            r#"{ distribution = "fixed", value = 0.005 }"#,
        ),
        ("max = [0.1, 0.1, 0.1]", "max = [100.0, 100.0, 100.0]"),
    ])
}

#[test]
fn two_billion_particles_are_refused_at_once_with_the_numbers() {
    let d = tmpdir("estimate", "huge");
    let sc = write(&d, "huge.toml", &huge(2_000_000_000));
    let out = d.join("out");
    for args in [
        vec!["check", arg(&sc)],
        vec!["run", arg(&sc), "--out", arg(&out)],
    ] {
        let t = Instant::now();
        let o = scree(&args);
        assert!(
            t.elapsed() < Duration::from_secs(2),
            "{args:?} took {:?}",
            t.elapsed()
        );
        let e = failed_with(&o, 2);
        for needle in [
            "2000000000 particles need about 2.20 TB of memory",
            "available",
            "particles[0].count",
            "--allow-large",
        ] {
            assert!(e.contains(needle), "{args:?}: missing {needle:?} in {e}");
        }
    }
    assert!(!out.exists(), "run wrote {out:?}");
}

#[test]
fn disk_estimate_of_a_drum_run_is_what_it_writes() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let sets = [
        "run.duration=0.2".to_string(),
        "output.frame_interval=0.01".to_string(),
    ];
    let sc = root.join("scenarios/drum-60.toml");
    let loaded = scree::scenario::Loaded::from_file(&sc, &sets).unwrap();
    let e = scree::driver::estimate::estimate(&loaded);
    let out = tmpdir("estimate", "drum").join("run");
    let o = scree(&[
        "run",
        arg(&sc),
        "--out",
        arg(&out),
        "-q",
        "--set",
        &sets[0],
        "--set",
        &sets[1],
    ]);
    assert!(o.status.success(), "{o:?}");
    fn size(p: &Path) -> u64 {
        if p.is_dir() {
            std::fs::read_dir(p)
                .unwrap()
                .map(|e| size(&e.unwrap().path()))
                .sum()
        } else {
            std::fs::metadata(p).unwrap().len()
        }
    }
    let written = size(&out) as f64;
    let estimated = e.disk() as f64;
    assert_eq!(e.frames, 21);
    assert!(
        (estimated - written).abs() < 0.1 * written,
        "estimated {estimated} B, written {written} B"
    );
}

/// A placement of three million particles (about 10 s) stopped by SIGINT
/// after 1.5 s: `check` and `run` exit with 130 within a second of the
/// signal, saying so, and `run` has written nothing.
#[test]
fn a_long_placement_stops_cleanly_on_sigint() {
    let d = tmpdir("estimate", "stop");
    let sc = write(&d, "big.toml", &huge(3_000_000));
    let out = d.join("out");
    for args in [
        vec!["check", arg(&sc)],
        vec!["run", arg(&sc), "--out", arg(&out), "--allow-large"],
    ] {
        let child = std::process::Command::new(env!("CARGO_BIN_EXE_scree"))
            .args(&args)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(1500));
        // SAFETY: signalling a child we spawned
        unsafe { libc::kill(child.id() as i32, libc::SIGINT) };
        let signalled = Instant::now();
        let o = child.wait_with_output().unwrap();
        assert!(
            signalled.elapsed() < Duration::from_secs(1),
            "{args:?}: {:?} to stop",
            signalled.elapsed()
        );
        assert_eq!(o.status.code(), Some(130), "{args:?}: {o:?}");
        let e = String::from_utf8_lossy(&o.stderr);
        assert!(
            e.contains(
                "stopped by SIGINT while placing the particles (3000000 asked); nothing was written"
            ),
            "{e}"
        );
    }
    assert!(!out.exists(), "run wrote {out:?}");
}

/// The box scenario (dt = 2e-5 s) with `run.duration` and `output.frame_interval` set.
fn box_for(duration: &str, frame_interval: &str) -> scree::scenario::Loaded {
    let sets = [
        format!("run.duration={duration}"),
        format!("output.frame_interval={frame_interval}"),
    ];
    scree::scenario::Loaded::from_text("box.toml", support::scenarios::BOX, &sets).unwrap()
}

/// At the largest step count a run takes (2^53 less a little), a frame
/// every step: the counts are exact and the bytes saturate instead of
/// wrapping to a few MB.
#[test]
fn the_largest_run_saturates_its_estimate() {
    let e = scree::driver::estimate::estimate(&box_for("1.8e11", "2e-5"));
    assert_eq!(e.steps, (1.8e11f64 / 2e-5).round() as u64);
    assert!(e.steps > 8_999_999_999_999_000, "{}", e.steps);
    assert_eq!(e.frames, e.steps + 1);
    assert_eq!(e.disk_frames, u64::MAX);
    assert_eq!(e.disk(), u64::MAX);
}

/// The rest of a run resumed half-way adds the outputs after the
/// checkpoint: of frames at 0, 0.01 and 0.02 s and rows every 0.005 s,
/// one frame and two rows; without frames in between, first and last.
#[test]
fn the_rest_of_a_run_counts_the_outputs_after_its_checkpoint() {
    let loaded = box_for("0.02", "0.01");
    let plan = scree::driver::Plan::new(&loaded);
    let whole = scree::driver::estimate::estimate(&loaded);
    let rest = scree::driver::estimate::remaining(&loaded, 500, &plan);
    assert_eq!((whole.frames, whole.steps), (3, 1000));
    assert_eq!((rest.frames, rest.steps), (1, 500));
    assert_eq!(whole.disk_series, 5 * rest.disk_series / 2);
    let e = scree::driver::estimate::estimate(&box_for("0.02", "0"));
    assert_eq!(e.frames, 2);
}
