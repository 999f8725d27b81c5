//! Messages on odd input: each problem reported once, on the key the user
//! gave, in words that are true; and the warnings `check` prints come with
//! `run` too.

//!
//! Facts checked: wall, material and inflow names whose `series.csv`
//! columns would coincide are refused by `check` and `run` (exit 2,
//! nothing written) naming the column and both names' keys; `run` prints
//! the mesh warnings `check` prints, `--quiet` or not; a zero inflow face
//! normal, a material's zero density and a mesh's zero scale each give one
//! error, on their own key; `--set` keys with an unclosed bracket, values
//! with a second line and integers past TOML's range are refused, an index
//! into a list the scenario does not give is told so, and the largest
//! documented seed is taken; an inflow that starts after the end, enters
//! behind a wall or into an outflow is warned of; an inflow-only check
//! prints no made-up mean radius; a scenario rebuilt from `summary.json`
//! is located by key, not by a line of a text the user never saw.

mod support;

use scree::scenario::{Loaded, ScenarioErrors};
use support::binary::{arg, failed_with, scree, scree_ok, stderr, stdout, tmpdir, write};
use support::scenarios::{BOX, FEED, box_with, edit};

fn dir(tag: &str) -> std::path::PathBuf {
    tmpdir("hostile_messages", tag)
}

/// The errors of `text` with overrides `sets`, which must be refused.
fn refused(text: &str, sets: &[&str]) -> ScenarioErrors {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Loaded::from_text("s.toml", text, &sets) {
        Ok(_) => panic!("accepted: {sets:?}"),
        Err(e) => e,
    }
}

/// The warnings `check` and `run` print for `text` with `sets`.
fn warnings(text: &str, sets: &[&str]) -> Vec<String> {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let l = Loaded::from_text("s.toml", text, &sets).unwrap();
    l.prepare().unwrap().warnings(&l)
}

const SECOND_WALL: &str = r#"
[[walls]]
name = "floor_model"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [1.0, 0.0, 0.0]
"#;

#[test]
fn names_whose_series_columns_coincide_are_refused_by_check_and_run() {
    let d = dir("collide");
    let f = write(&d, "s.toml", &format!("{BOX}{SECOND_WALL}"));
    let e = failed_with(&scree(&["check", arg(&f)]), 2);
    assert!(
        e.contains("s.toml:37:8: `walls[1].name`: value \"floor_model\": its series.csv column floor_model_"),
        "{e}"
    );
    assert!(e.contains("for walls[0] \"floor\""), "{e}");
    assert_eq!(e.lines().count(), 1, "{e}");
    let out = d.join("out");
    let e = failed_with(&scree(&["run", arg(&f), "--out", arg(&out), "-q"]), 2);
    assert!(e.contains("`walls[1].name`"), "{e}");
    assert!(!out.exists(), "run wrote {out:?}");
    // a wall and an inflow: inflow_backlog_fx
    let e = refused(
        FEED,
        &["walls.floor.name=inflow_backlog", "inflows.feed.name=fx"],
    )
    .to_string();
    assert!(
        e.contains("`walls[0].name`: value \"inflow_backlog\": its series.csv column inflow_backlog_fx would also be written for inflows[0] \"fx\""),
        "{e}"
    );
    // a wall and the audit's own columns: work_unbalanced
    let audit = ["output.energy_audit=true", "walls.floor.name=unbalanced"];
    let e = refused(BOX, &audit).to_string();
    assert!(
        e.contains(
            "column work_unbalanced would also be written as one of series.csv's own columns"
        ),
        "{e}"
    );
    // without the audit there is no such column: taken
    Loaded::from_text("s.toml", BOX, &["walls.floor.name=unbalanced".into()]).unwrap();
    // a material and a wall: mass_in_system_fx
    let mats = "[[materials]]\nname = \"fx\"\ndensity = 2500.0\n\n[[particles]]";
    let text = edit(
        &edit(BOX, "[[particles]]", mats),
        "density = 2500.0\nradius",
        "material = \"fx\"\nradius",
    );
    let e = refused(&text, &["walls.floor.name=mass_in_system"]).to_string();
    assert!(e.contains("column mass_in_system_fx"), "{e}");
}

#[test]
fn run_prints_the_mesh_warnings_that_check_prints() {
    let d = dir("mm");
    // a floor 300 mm across, read as metres
    write(
        &d,
        "floor.obj",
        "v -100 -100 0\nv 200 -100 0\nv 200 200 0\nv -100 200 0\nf 1 2 3\nf 1 3 4\n",
    );
    let text = edit(
        BOX,
        "kind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]",
        "kind = \"mesh\"\nfile = \"floor.obj\"",
    );
    let f = write(&d, "s.toml", &text);
    let check = stdout(&scree_ok(&["check", arg(&f)]));
    let warned: Vec<&str> = check
        .lines()
        .filter(|l| l.starts_with("warning:"))
        .collect();
    assert!(
        warned
            .iter()
            .any(|l| l.contains("mesh `floor`") && l.contains("a file in mm needs scale = 0.001")),
        "{check}"
    );
    for quiet in [true, false] {
        let out = d.join(format!("out-{quiet}"));
        let mut args = vec!["run", arg(&f), "--out", arg(&out)];
        args.extend(["--set", "run.duration=0.0002"]);
        if quiet {
            args.push("--quiet");
        }
        let e = stderr(&scree_ok(&args));
        for w in &warned {
            assert!(e.contains(w), "run (quiet {quiet}) did not print {w}:\n{e}");
        }
    }
}

#[test]
fn a_refused_value_is_one_error_on_its_own_key() {
    // a zero face normal: nothing else is checked against it
    let e = refused(FEED, &["inflows.feed.face.normal=[0, 0, 0]"]);
    assert_eq!(e.0.len(), 1, "{e}");
    assert_eq!(e.0[0].key, "inflows[0].face.normal");
    let rect = "inflows.feed.face={ kind = \"rectangle\", center = [0.0, 0.0, 0.1], normal = [0.0, 0.0, 0.0], u = [0.0, 0.0, 1.0], size = [0.03, 0.03] }";
    let e = refused(FEED, &[rect]);
    assert_eq!(e.0.len(), 1, "{e}");
    // a material's density is checked on the material only
    let text = edit(
        &edit(
            FEED,
            "[[walls]]",
            "[[materials]]\nname = \"glass\"\ndensity = 2500.0\n\n[[walls]]",
        ),
        "density = 2500.0\nmass_rate",
        "material = \"glass\"\nmass_rate",
    );
    let e = refused(&text, &["materials.0.density=0"]);
    assert_eq!(e.0.len(), 1, "{e}");
    assert_eq!(e.0[0].key, "materials[0].density");
    // a mesh's zero scale: no internal error about the mesh's options
    let mesh = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/meshes/drum-60.stl");
    let text = edit(
        BOX,
        "kind = \"plane\"\npoint = [0.0, 0.0, 0.0]\nnormal = [0.0, 0.0, 1.0]",
        &format!("kind = \"mesh\"\nfile = {mesh:?}\nscale = 0.0"),
    );
    let e = refused(&text, &[]);
    assert_eq!(e.0.len(), 1, "{e}");
    assert_eq!(e.0[0].key, "walls[0].scale");
    // ... but the file's own problems are still reported with it
    let text = edit(&text, "drum-60.stl", "no-such.stl");
    let e = refused(&text, &[]).to_string();
    assert!(
        e.contains("`walls[0].scale`") && e.contains("no-such.stl"),
        "{e}"
    );
}

#[test]
fn set_keys_and_values_are_read_whole_or_refused() {
    // an unclosed bracket is not walls[0].scale
    let e = refused(BOX, &["walls[0.scale=2"]).to_string();
    assert!(
        e.contains("`walls[0` has a `[` with no `]` after it"),
        "{e}"
    );
    for bad in [
        "walls[x].scale=2",
        "walls[0]scale=2",
        "run..dt=1",
        "walls]0.scale=2",
    ] {
        let e = refused(BOX, &[bad]).to_string();
        assert!(e.contains(&format!("--set {bad}: ")), "{bad}: {e}");
    }
    // a second line is not dropped
    let e = refused(BOX, &["run.duration=0.02\ndt=1"]).to_string();
    assert!(e.contains("more than one TOML value"), "{e}");
    // a list the scenario does not give has no elements to select
    let e = refused(BOX, &["run.gravity[5]=1"]).to_string();
    assert!(
        e.contains("`run.gravity` is not given in the scenario, so it has no element [5]"),
        "{e}"
    );
    let e = refused(BOX, &["run.dt.x=1"]).to_string();
    assert!(e.contains("`run.dt` is a single value"), "{e}");
}

#[test]
fn seeds_to_the_documented_limit_are_taken_and_past_it_refused() {
    let max = i64::MAX.to_string();
    let l = Loaded::from_text("s.toml", BOX, &[format!("run.seed={max}")]).unwrap();
    assert_eq!(l.setup.seed, i64::MAX as u64);
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.md")).unwrap();
    assert!(doc.contains("| `seed` | integer | - | `1` | 0 .. 2^63-1"));
    for big in ["9223372036854775808", "18446744073709551615"] {
        let e = refused(BOX, &[&format!("run.seed={big}")]).to_string();
        assert!(
            e.contains(&format!(
                "`run.seed`: value {big} is out of range; allowed: a whole number >= 0 (at most {max})"
            )),
            "{e}"
        );
        let text = edit(BOX, "dt = 2e-5", &format!("dt = 2e-5\nseed = {big}"));
        let e = refused(&text, &[]).to_string();
        assert!(
            e.contains("s.toml:4:8") && e.contains(&format!("at most {max}")),
            "{e}"
        );
    }
}

#[test]
fn inflows_that_cannot_feed_the_run_are_warned_of() {
    assert!(warnings(FEED, &[]).is_empty(), "{:?}", warnings(FEED, &[]));
    let late = warnings(FEED, &["inflows.feed.start=0.6", "inflows.feed.stop=0.7"]);
    assert_eq!(late.len(), 1, "{late:?}");
    assert!(late[0].starts_with(
        "inflows[0] `feed`: it starts at 0.6 s, not before the run ends at run.duration = 0.5 s"
    ));
    let behind = warnings(FEED, &["inflows.feed.face.center=[0.0, 0.0, -0.1]"]);
    assert_eq!(behind.len(), 1, "{behind:?}");
    assert!(
        behind[0].contains("[0, 0, -0.1025] m is behind wall `floor`"),
        "{behind:?}"
    );
    let drained = warnings(FEED, &["outflows.edge.region.min=[-1.0, -1.0, -1.0]"]);
    assert_eq!(drained.len(), 1, "{drained:?}");
    assert!(drained[0].contains("outflows[0] `edge` deletes particles at its face's middle"));
    // and `check` prints them
    let d = dir("inflow");
    let f = write(&d, "s.toml", FEED);
    let o = stdout(&scree_ok(&[
        "check",
        arg(&f),
        "--set",
        "inflows.feed.start=0.6",
        "--set",
        "inflows.feed.stop=0.7",
    ]));
    assert!(
        o.contains("warning: inflows[0] `feed`: it starts at 0.6 s"),
        "{o}"
    );
}

#[test]
fn an_inflow_only_check_prints_the_inflows_radii() {
    let d = dir("radius");
    let f = write(&d, "s.toml", FEED);
    let o = stdout(&scree_ok(&["check", arg(&f)]));
    let line = o.lines().find(|l| l.starts_with("radius:")).unwrap();
    assert_eq!(
        line,
        "radius: no particles at the start; the inflows' radii from 2.0000e-3 m to 2.5000e-3 m"
    );
    // the scenario reference says what is accepted
    let doc =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/docs/scenario.md")).unwrap();
    assert!(
        doc.contains("at least one `[[particles]]`\ngroup or one `[[inflows]]` entry are required")
    );
    let with_group = stdout(&scree_ok(&["check", arg(&write(&d, "b.toml", BOX))]));
    assert!(with_group.contains("radius: min 4.0"), "{with_group}");
}

#[test]
fn a_scenario_from_summary_json_is_located_by_key() {
    let d = dir("summary");
    let f = write(
        &d,
        "s.toml",
        &box_with(&[("duration = 0.02", "duration = 0.001")]),
    );
    let out = d.join("out");
    scree_ok(&["run", arg(&f), "--out", arg(&out), "-q"]);
    let sp = out.join("summary.json");
    let mut summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(&sp).unwrap()).unwrap();
    summary["scenario"]["run"]["dt"] = serde_json::json!(-1.0);
    std::fs::write(&sp, serde_json::to_string_pretty(&summary).unwrap()).unwrap();
    let o = scree(&["analyze", arg(&out)]);
    assert!(!o.status.success());
    let e = stderr(&o);
    assert!(
        e.contains(&format!(
            "{}, its `scenario` table: `run.dt`: value -1",
            sp.display()
        )),
        "{e}"
    );
    assert!(!e.contains("(scenario):"), "{e}");
}
