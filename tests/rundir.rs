//! A user's files and runs are never lost: the run directory's inputs,
//! `--force`, and resuming a mesh run from anywhere.
//!
//! Facts checked: a mesh run started with a bare scenario file name
//! resumes from another working directory, bit-identically to a straight
//! run, and its `summary.json` counts every step of the run; a mesh file
//! that has moved is refused with the way out named, `--mesh WALL=PATH`
//! resumes on it bit-identically and a different mesh there is refused;
//! `--force` removes scree's frames and checkpoints and keeps the user's
//! files beside them; `--force` refuses to replace the scenario file or a
//! mesh being run, leaving it as it was; a run directory whose name is not UTF-8 runs
//! and resumes; `--from` of a missing file and `--until` before the
//! checkpoint say what was wrong.

mod support;

use std::path::{Path, PathBuf};
use std::process::Command;
use support::binary::{BIN, arg, failed_with, scree, scree_ok, tmpdir, write};
use support::scenarios::box_with;

/// A square tray of two triangles, 0.4 m on a side, in the plane z = 0
/// (ASCII STL, m).
fn tray_stl(z: f64) -> String {
    let v = |x: f64, y: f64| format!("      vertex {x} {y} {z}\n");
    let facet = |a: String, b: String, c: String| {
        format!("  facet normal 0 0 1\n    outer loop\n{a}{b}{c}    endloop\n  endfacet\n")
    };
    format!(
        "solid tray\n{}{}endsolid tray\n",
        facet(v(-0.15, -0.15), v(0.25, -0.15), v(0.25, 0.25)),
        facet(v(-0.15, -0.15), v(0.25, 0.25), v(-0.15, 0.25)),
    )
}

/// The small box of spheres falling onto a meshed tray read from
/// `meshes/tray.stl`, relative to the scenario file.
fn tray_scenario() -> String {
    box_with(&[(
        "name = \"floor\"\nkind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]",
        "name = \"tray\"\nkind = \"mesh\"\nfile = \"meshes/tray.stl\"",
    )])
}

/// A folder holding `s.toml` and `meshes/tray.stl`.
fn tray_case(tag: &str) -> PathBuf {
    let d = tmpdir("rundir", tag);
    write(&d, "s.toml", &tray_scenario());
    std::fs::create_dir_all(d.join("meshes")).unwrap();
    write(&d.join("meshes"), "tray.stl", &tray_stl(0.0));
    d
}

/// `scree run d/s.toml --out OUT -q EXTRA...`, asserting that it succeeds.
fn run_tray(d: &Path, out: &Path, extra: &[&str]) {
    let sc = d.join("s.toml");
    scree_ok(&[&["run", arg(&sc), "--out", arg(out), "-q"][..], extra].concat());
}

/// `scree ARGS` run in `cwd`.
fn scree_in(cwd: &Path, args: &[&str]) -> std::process::Output {
    Command::new(BIN)
        .args(args)
        .current_dir(cwd)
        .output()
        .unwrap()
}

fn summary_steps(dir: &Path) -> u64 {
    let s: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap();
    s["steps"].as_u64().unwrap()
}

#[test]
fn bare_name_mesh_run_resumes_from_elsewhere_and_counts_all_steps() {
    let d = tray_case("bare");
    // the straight run to 0.03 s, for the bits
    let whole = d.join("whole");
    run_tray(&d, &whole, &["--set", "run.duration=0.03"]);
    // started with a bare file name from the scenario's folder
    let o = scree_in(&d, &["run", "s.toml", "--out", "split", "-q"]);
    assert!(o.status.success(), "{}", support::binary::stderr(&o));
    let split = d.join("split");
    let resolved = std::fs::read_to_string(split.join("scenario.toml")).unwrap();
    let t: toml::Table = toml::from_str(&resolved).unwrap();
    let file = t["walls"][0]["file"].as_str().unwrap();
    assert!(Path::new(file).is_absolute(), "{file}");
    assert!(Path::new(file).is_file(), "{file}");
    // resumed from the test's own working directory
    scree_ok(&["resume", arg(&split), "--until", "0.03", "-q"]);
    assert_eq!(summary_steps(&split), 1500);
    assert_eq!(summary_steps(&whole), 1500);
    for f in ["series.csv", "frames/particles_000003.vtu"] {
        assert!(
            std::fs::read(whole.join(f)).unwrap() == std::fs::read(split.join(f)).unwrap(),
            "{f} differs"
        );
    }
}

#[test]
fn moved_mesh_is_named_and_resumes_with_mesh_override() {
    let d = tray_case("moved");
    let (whole, split) = (d.join("whole"), d.join("split"));
    run_tray(&d, &whole, &["--set", "run.duration=0.03"]);
    run_tray(&d, &split, &[]);
    let moved = d.join("elsewhere");
    std::fs::create_dir_all(&moved).unwrap();
    std::fs::rename(d.join("meshes/tray.stl"), moved.join("tray.stl")).unwrap();
    let before = std::fs::read(split.join("series.csv")).unwrap();

    let e = failed_with(&scree(&["resume", arg(&split), "--until", "0.03"]), 2);
    assert!(
        e.contains("the mesh of wall `tray` is not at") && e.contains("--mesh tray="),
        "{e}"
    );
    // a different mesh at the new place: refused by the checkpoint's CRC32
    let other = d.join("other.stl");
    std::fs::write(&other, tray_stl(0.001)).unwrap();
    let e = failed_with(
        &scree(&[
            "resume",
            arg(&split),
            "--until",
            "0.03",
            "--mesh",
            &format!("tray={}", arg(&other)),
        ]),
        2,
    );
    assert!(e.contains("another mesh for wall \"tray\""), "{e}");
    assert_eq!(std::fs::read(split.join("series.csv")).unwrap(), before);
    let e = failed_with(&scree(&["resume", arg(&split), "--mesh", "floor=x.stl"]), 2);
    assert!(
        e.contains("no mesh wall `floor`; its mesh walls: tray"),
        "{e}"
    );

    let new = format!("tray={}", arg(&moved.join("tray.stl")));
    scree_ok(&[
        "resume",
        arg(&split),
        "--until",
        "0.03",
        "-q",
        "--mesh",
        &new,
    ]);
    assert_eq!(
        std::fs::read(whole.join("series.csv")).unwrap(),
        std::fs::read(split.join("series.csv")).unwrap()
    );
    // the run directory now knows where the mesh is: no --mesh needed again
    let text = std::fs::read_to_string(split.join("scenario.toml")).unwrap();
    assert!(text.contains(arg(&moved.join("tray.stl"))), "{text}");
    scree_ok(&["resume", arg(&split), "--until", "0.035", "-q"]);
}

#[test]
fn force_keeps_the_users_files_in_frames_and_checkpoints() {
    let d = tray_case("force");
    let out = d.join("out");
    run_tray(&d, &out, &["--set", "checkpoint.interval=0.005"]);
    let frames = out.join("frames");
    let cks = out.join("checkpoints");
    assert!(frames.join("particles_000002.vtu").is_file());
    write(&frames, "view.pvsm", "my ParaView state");
    write(&frames, "particles_best.vtu", "my frame");
    write(&cks, "before-change.bin", "my copy");
    // named like scree's, but not with its twelve digits: the user's
    write(&cks, "checkpoint-7.bin", "my numbered copy");
    write(&out, "notes.txt", "mine");
    let n_ck = |dir: &Path| {
        std::fs::read_dir(dir)
            .unwrap()
            .filter(|e| {
                let name = e.as_ref().unwrap().file_name();
                scree::output::own::is_checkpoint(&name.to_string_lossy())
            })
            .count()
    };
    assert_eq!(n_ck(&cks), 2);
    // a shorter run, whose checkpoint rotation must pass the user's by too
    run_tray(
        &d,
        &out,
        &[
            "--force",
            "--set",
            "run.duration=0.004",
            "--set",
            "checkpoint.interval=0.001",
        ],
    );
    for (dir, f, text) in [
        (&frames, "view.pvsm", "my ParaView state"),
        (&frames, "particles_best.vtu", "my frame"),
        (&cks, "before-change.bin", "my copy"),
        (&cks, "checkpoint-7.bin", "my numbered copy"),
        (&out, "notes.txt", "mine"),
    ] {
        assert_eq!(std::fs::read_to_string(dir.join(f)).unwrap(), text, "{f}");
    }
    // frames at 0 and at the end; the earlier run's third is gone
    assert!(frames.join("particles_000001.vtu").is_file());
    assert!(!frames.join("particles_000002.vtu").exists());
    assert_eq!(n_ck(&cks), 2);
    assert!(cks.join("checkpoint-000000000200.bin").is_file());
}

#[test]
fn force_refuses_to_replace_the_scenario_being_run() {
    let d = tray_case("input");
    let out = d.join("u3");
    run_tray(&d, &out, &[]);
    // the user edits the run's scenario.toml in place and runs it into its own folder
    let mine = format!("# my commented copy\n{}", tray_scenario())
        .replace("meshes/tray.stl", arg(&d.join("meshes/tray.stl")));
    let sc = write(&out, "scenario.toml", &mine);
    let series = std::fs::read(out.join("series.csv")).unwrap();
    let e = failed_with(&scree(&["run", arg(&sc), "--out", arg(&out), "--force"]), 2);
    assert!(
        e.contains("--force would replace") && e.contains("the scenario file"),
        "{e}"
    );
    assert!(e.contains(&sc.display().to_string()), "{e}");
    assert_eq!(std::fs::read_to_string(&sc).unwrap(), mine);
    assert_eq!(std::fs::read(out.join("series.csv")).unwrap(), series);
    // the same file by another name (a symbolic link) is the same input
    let link = d.join("link.toml");
    std::os::unix::fs::symlink(&sc, &link).unwrap();
    failed_with(
        &scree(&["run", arg(&link), "--out", arg(&out), "--force"]),
        2,
    );
    assert_eq!(std::fs::read_to_string(&sc).unwrap(), mine);
    // a mesh kept under one of scree's names (any name but .obj reads as STL)
    let mesh = out.join("summary.json");
    std::fs::write(&mesh, tray_stl(0.0)).unwrap();
    let other = write(
        &d,
        "other.toml",
        &tray_scenario().replace("meshes/tray.stl", arg(&mesh)),
    );
    let e = failed_with(
        &scree(&["run", arg(&other), "--out", arg(&out), "--force"]),
        2,
    );
    assert!(e.contains("the mesh of wall `tray`"), "{e}");
    assert_eq!(std::fs::read_to_string(&mesh).unwrap(), tray_stl(0.0));
}

#[test]
fn run_directory_with_a_non_utf8_name_runs_and_resumes() {
    use std::os::unix::ffi::OsStrExt;
    let d = tray_case("utf8");
    let out = d.join(std::ffi::OsStr::from_bytes(b"out-\xff"));
    let o = Command::new(BIN)
        .arg("run")
        .arg(d.join("s.toml"))
        .arg("--out")
        .arg(&out)
        .arg("-q")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", support::binary::stderr(&o));
    let o = Command::new(BIN)
        .arg("resume")
        .arg(&out)
        .args(["--until", "0.03", "-q"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", support::binary::stderr(&o));
    assert_eq!(summary_steps(&out), 1500);
    // a scenario file whose own name is not UTF-8
    let sc = d.join(std::ffi::OsStr::from_bytes(b"s-\xfe.toml"));
    std::fs::copy(d.join("s.toml"), &sc).unwrap();
    let o = Command::new(BIN)
        .arg("run")
        .arg(&sc)
        .arg("--out")
        .arg(d.join("other"))
        .arg("-q")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", support::binary::stderr(&o));
    // in a folder whose name is not UTF-8, a relative mesh path cannot be
    // stored: refused, naming the key
    let odd = d.join(std::ffi::OsStr::from_bytes(b"case-\xfd"));
    std::fs::create_dir_all(odd.join("meshes")).unwrap();
    std::fs::copy(d.join("s.toml"), odd.join("s.toml")).unwrap();
    std::fs::copy(d.join("meshes/tray.stl"), odd.join("meshes/tray.stl")).unwrap();
    let o = Command::new(BIN)
        .arg("check")
        .arg(odd.join("s.toml"))
        .output()
        .unwrap();
    let e = failed_with(&o, 2);
    assert!(
        e.contains("walls[0].file") && e.contains("not UTF-8"),
        "{e}"
    );
}

#[test]
fn from_and_until_messages_say_what_was_wrong() {
    let d = tray_case("msgs");
    let out = d.join("out");
    run_tray(&d, &out, &[]);
    let e = failed_with(&scree(&["resume", arg(&out), "--from", "nope.bin"]), 2);
    assert!(
        e.contains("--from nope.bin: no such checkpoint")
            && e.contains("checkpoint-000000001000.bin (step 1000)")
            && !e.contains("older"),
        "{e}"
    );
    let e = failed_with(&scree(&["resume", arg(&out), "--until", "0.01"]), 2);
    assert!(
        e.contains("--until 0.01") && !e.contains("pass --until"),
        "{e}"
    );
}

#[test]
fn an_unreadable_series_refuses_resume_before_frames_are_cut() {
    let d = tray_case("fifo_series");
    let out = d.join("out");
    run_tray(&d, &out, &["--set", "checkpoint.interval=0.005"]);
    // the checkpoint at 0.015 s lists frames 0 and 1; frame 2 (0.02 s) would go
    let series = out.join("series.csv");
    std::fs::remove_file(&series).unwrap();
    let c = std::ffi::CString::new(series.to_str().unwrap()).unwrap();
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o644) }, 0);
    let pvd = std::fs::read(out.join("particles.pvd")).unwrap();
    let e = failed_with(
        &scree(&["resume", arg(&out), "--from", "checkpoint-000000000750.bin"]),
        2,
    );
    assert!(e.contains("series.csv"), "{e}");
    assert!(out.join("frames/particles_000002.vtu").is_file());
    assert_eq!(std::fs::read(out.join("particles.pvd")).unwrap(), pvd);
}
