//! Messages of refused scenarios: the key, the value, what is allowed and
//! where, from the file or from `--set`.

use super::{Loaded, ScenarioErrors};
use crate::contact::ContactLaw;

/// A small box of spheres over a floor.
pub(super) const BOX: &str = r#"[run]
duration = 0.02
dt = 2e-5

[contact]
kn = 1.0e4
ks = 3.0e3

[contact.pp]
restitution = 0.5
mu_s = 0.5

[contact.wp]
restitution = 0.5
mu_s = 0.5

[[particles]]
count = 40
density = 2500.0
radius = { distribution = "uniform", min = 0.004, max = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.0], max = [0.1, 0.1, 0.1] }

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
"#;

/// The errors of `text` (as `s.toml`) with `sets`, which must be refused.
pub(super) fn refused_errors(text: &str, sets: &[&str]) -> ScenarioErrors {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    match Loaded::from_text("s.toml", text, &sets) {
        Ok(_) => panic!("accepted: {sets:?}"),
        Err(e) => e,
    }
}

/// The error text of `text` with `sets`, which must be refused.
fn refused(text: &str, sets: &[&str]) -> String {
    refused_errors(text, sets).to_string()
}

/// BOX with `from` replaced by `to`, and `file:line:col` of where `to` starts
/// plus `col` characters (the start of its value).
fn edited(from: &str, to: &str, col: usize) -> (String, String) {
    assert!(BOX.contains(from), "{from}");
    let at = BOX.find(from).unwrap();
    let line = BOX[..at].matches('\n').count() + 1;
    let start = at - BOX[..at].rfind('\n').map_or(0, |k| k + 1) + 1;
    (
        BOX.replacen(from, to, 1),
        format!("s.toml:{line}:{}", start + col),
    )
}

fn has(e: &str, needles: &[&str]) {
    for n in needles {
        assert!(e.contains(n), "missing {n:?} in {e}");
    }
}

#[test]
fn scenario_box_loads_with_the_default_contact_law() {
    let l = Loaded::from_text("s.toml", BOX, &[]).unwrap();
    assert_eq!(l.setup.law, ContactLaw::default());
    assert_eq!(l.scenario.contact.damping, "nrd");
    assert_eq!(l.scenario.contact.rolling, "epsd");
}

#[test]
fn scenario_negative_count_says_a_whole_number_of_at_least_one() {
    let e = refused(BOX, &["particles.0.count=-3"]);
    has(
        &e,
        &[
            "--set particles.0.count=-3",
            "`particles[0].count`",
            "`-3`",
            "expected a whole number >= 1 (at most 2147483647)",
        ],
    );
    // the same in the file, with its place
    let (text, place) = edited("count = 40", "count = -3", 8);
    let e = refused(&text, &[]);
    has(
        &e,
        &[
            &format!("{place}: `particles[0].count`"),
            "`-3`",
            "a whole number >= 1 (at most 2147483647)",
        ],
    );
    // not a whole number at all
    let e = refused(BOX, &["particles.0.count=1.5"]);
    has(&e, &["`1.5`", "expected a whole number >= 1"]);
    // zero is refused with the same range
    let e = refused(BOX, &["particles.0.count=0"]);
    has(
        &e,
        &[
            "`particles[0].count`",
            "value 0 is out of range; allowed: a whole number >= 1 (at most 2147483647)",
        ],
    );
}

#[test]
fn scenario_every_integer_key_states_its_range() {
    let cases = [
        ("run.seed=-1", "`run.seed`", "a whole number >= 0"),
        (
            "neighbor.reorder_interval=-1",
            "`neighbor.reorder_interval`",
            "a whole number of steps >= 0",
        ),
        (
            "checkpoint.keep=-1",
            "`checkpoint.keep`",
            "a whole number >= 1 (at most 1000)",
        ),
        (
            "checkpoint.keep=1001",
            "`checkpoint.keep`",
            "value 1001 is out of range; allowed: a whole number >= 1 (at most 1000)",
        ),
        (
            "checks.scan_interval=-1",
            "`checks.scan_interval`",
            "a whole number of steps >= 1 (at most 1000000)",
        ),
        (
            "checks.scan_interval=0",
            "`checks.scan_interval`",
            "value 0 is out of range; allowed: a whole number of steps >= 1 (at most 1000000)",
        ),
        (
            "particles.0.max_attempts=-1",
            "`particles[0].max_attempts`",
            "a whole number >= 1 (at most 1000000)",
        ),
        (
            "particles.0.max_attempts=1000001",
            "`particles[0].max_attempts`",
            "value 1000001 is out of range; allowed: a whole number >= 1 (at most 1000000)",
        ),
    ];
    for (set, key, allowed) in cases {
        let e = refused(BOX, &[set]);
        has(&e, &[&format!("--set {set}"), key, allowed]);
    }
    // the seed is not a whole number, in the file: the same range, with its place
    let (text, place) = edited("dt = 2e-5", "seed = 0.5\ndt = 2e-5", 7);
    let e = refused(&text, &[]);
    has(
        &e,
        &[
            &format!("{place}: `run.seed`"),
            "`0.5`",
            "expected a whole number >= 0",
        ],
    );
}

#[test]
fn scenario_misspelt_value_gets_a_suggestion_in_set_and_file() {
    let e = refused(BOX, &["contact.damping=nrdd"]);
    has(
        &e,
        &[
            "--set contact.damping=nrdd",
            "`contact.damping`",
            "value \"nrdd\" is not allowed; allowed: \"rd\", \"nrd\" (did you mean `nrd`?)",
        ],
    );
    let (text, place) = edited("kn = 1.0e4", "damping = \"nrdd\"\nkn = 1.0e4", 10);
    let e = refused(&text, &[]);
    has(
        &e,
        &[
            &format!("{place}: `contact.damping`"),
            "\"nrdd\"",
            "(did you mean `nrd`?)",
        ],
    );
    // every choice, in the file
    let cases = [
        (
            "kind = \"plane\"",
            "kind = \"plnae\"",
            7,
            "walls[0].kind",
            "plane",
        ),
        (
            "distribution = \"uniform\"",
            "distribution = \"unifrom\"",
            15,
            "particles[0].radius.distribution",
            "uniform",
        ),
        (
            "kind = \"box\"",
            "kind = \"bxo\"",
            7,
            "particles[0].region.kind",
            "box",
        ),
        (
            "kn = 1.0e4",
            "bending = \"SSR\"\nkn = 1.0e4",
            10,
            "contact.bending",
            "ssr",
        ),
        (
            "kn = 1.0e4",
            "rolling = \"epds\"\nkn = 1.0e4",
            10,
            "contact.rolling",
            "epsd",
        ),
        (
            "kn = 1.0e4",
            "normal = \"hooek\"\nkn = 1.0e4",
            9,
            "contact.normal",
            "hooke",
        ),
    ];
    for (from, to, col, key, meant) in cases {
        let (text, place) = edited(from, to, col);
        let e = refused(&text, &[]);
        has(
            &e,
            &[
                &format!("{place}: `{key}`"),
                "is not allowed; allowed: ",
                &format!("(did you mean `{meant}`?)"),
            ],
        );
    }
}

#[test]
fn scenario_unlike_value_gets_no_suggestion() {
    let e = refused(BOX, &["contact.damping=xx"]);
    has(
        &e,
        &["value \"xx\" is not allowed; allowed: \"rd\", \"nrd\""],
    );
    assert!(!e.contains("did you mean"), "{e}");
}

#[test]
fn scenario_misspelt_list_element_name_gets_a_suggestion() {
    let e = refused(BOX, &["walls.flor.normal=[0, 0, 1]"]);
    has(
        &e,
        &[
            "--set walls.flor.normal=[0, 0, 1]",
            "no element named `flor` in this list (did you mean `floor`?)",
        ],
    );
}

#[test]
fn scenario_value_and_range_problems_are_reported_together() {
    let e = refused(
        BOX,
        &[
            "contact.damping=nrdd",
            "contact.pp.restitution=1.5",
            "checkpoint.keep=0",
        ],
    );
    assert_eq!(e.lines().count(), 3, "{e}");
    has(
        &e,
        &[
            "(did you mean `nrd`?)",
            "`contact.pp.restitution`",
            "`checkpoint.keep`",
        ],
    );
}

/// BOX with a motion list on its floor.
fn with_motion(motion: &str) -> String {
    format!("{BOX}{motion}")
}

#[test]
fn scenario_motion_list_composes_in_order() {
    let text = with_motion(
        r#"
[[walls.motion]]
kind = "spin"
rpm = 8.0
axis = [0.0, 0.0, 1.0]

[[walls.motion]]
kind = "angles"
axis = [1.0, 0.0, 0.0]
point = [0.0, 0.0, 0.5]
angles = [[0.0, 0.0], [0.01, 30.0]]

[[walls.motion]]
kind = "path"
path = [[0.0, 0.0, 0.0, 0.0], [0.02, 0.0, 0.0, 0.1]]
"#,
    );
    let l = Loaded::from_text("s.toml", &text, &[]).unwrap();
    let m = &l.setup.walls[0].motion;
    assert_eq!(m.len(), 3);
    match &m[1] {
        crate::walls::Motion::Angles { program, .. } => {
            assert_eq!(program.points[1], (0.01, 30f64.to_radians()))
        }
        other => panic!("{other:?}"),
    }
}

#[test]
fn scenario_bad_motion_names_the_key_and_what_is_allowed() {
    let e = refused(&with_motion("\n[[walls.motion]]\nkind = \"twirl\"\n"), &[]);
    has(
        &e,
        &[
            "walls[0].motion[0].kind",
            "\"spin\", \"angles\", \"velocity\", \"path\"",
        ],
    );
    let e = refused(
        &with_motion(
            "\n[[walls.motion]]\nkind = \"velocity\"\nvelocity = [0.1, 0.0, 0.0]\nrpm = 3.0\n",
        ),
        &[],
    );
    has(
        &e,
        &[
            "walls[0].motion[0].rpm",
            "not used for motion kind = \"velocity\"",
        ],
    );
    let e = refused(
        &with_motion("\n[[walls.motion]]\nkind = \"angles\"\nangles = [[0.0, 0.0], [0.0, 10.0]]\n"),
        &[],
    );
    has(
        &e,
        &[
            "walls[0].motion[0].angles[1]",
            "must be after the previous row's 0 s",
        ],
    );
    let e = refused(&with_motion("\n[[walls.motion]]\nkind = \"spin\"\n"), &[]);
    has(
        &e,
        &[
            "walls[0].motion[0].rpm",
            "missing; required for motion kind = \"spin\"",
        ],
    );
    let e = refused(
        &with_motion(
            "\n[walls.rotation]\nrpm = 1.0\n[[walls.motion]]\nkind = \"spin\"\nrpm = 2.0\n",
        ),
        &[],
    );
    has(&e, &["either rotation or motion"]);
}

/// BOX with a mesh wall reading `file` (the floor plane stays).
fn with_mesh(file: &str, more: &str) -> String {
    format!("{BOX}\n[[walls]]\nname = \"chute\"\nkind = \"mesh\"\nfile = {file:?}\n{more}")
}

#[test]
fn scenario_bad_mesh_files_are_named_with_the_key() {
    let dir = std::env::temp_dir().join(format!("scree-scenario-mesh-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let name = dir.join("s.toml").display().to_string();
    let refused_at = |text: &str| match Loaded::from_text(&name, text, &[]) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    };
    // missing, relative to the scenario's folder
    let e = refused_at(&with_mesh("nowhere.stl", ""));
    has(&e, &["walls[1].file", "nowhere.stl"]);
    // garbage and empty files
    std::fs::write(dir.join("junk.stl"), b"\x01\x02 not a mesh").unwrap();
    has(
        &refused_at(&with_mesh("junk.stl", "")),
        &["walls[1].file", "junk.stl"],
    );
    std::fs::write(dir.join("empty.stl"), b"").unwrap();
    has(
        &refused_at(&with_mesh("empty.stl", "")),
        &["walls[1].file", "empty.stl"],
    );
    // a good file with bad placement keys
    let tri = [[glam::DVec3::ZERO, glam::DVec3::X, glam::DVec3::Y]];
    crate::walls::trimesh::write_stl(&dir.join("tri.stl"), &tri).unwrap();
    let e = refused_at(&with_mesh(
        "tri.stl",
        "scale = 0.0\nrotate_axis = [0.0, 0.0, 1.0]\n",
    ));
    has(
        &e,
        &[
            "walls[1].scale",
            "value 0 is out of range",
            "walls[1].rotate_degrees",
            "missing; required with rotate_axis",
        ],
    );
    let ok = Loaded::from_text(&name, &with_mesh("tri.stl", "scale = 0.001\n"), &[]).unwrap();
    let m = ok.setup.walls[1].mesh.as_ref().unwrap();
    assert_eq!(m.mesh.len(), 1);
    assert!((m.mesh.report.max.x - 0.001).abs() < 1e-15);
    assert_eq!(m.source, dir.join("tri.stl").display().to_string());
    // a 1 mm mesh among 4-5 mm spheres is flagged (a file in m read with
    // scale = 0.001), a 1 m one is not
    let warned = |scale: &str| {
        let l = Loaded::from_text(&name, &with_mesh("tri.stl", scale), &[]).unwrap();
        l.prepare().unwrap().derived.meshes[0].warnings.clone()
    };
    let w = warned("scale = 0.001\n");
    assert!(w.len() == 1 && w[0].contains("is scale right"), "{w:?}");
    assert!(warned("").is_empty());
    // mesh keys on another kind
    let e = refused(
        &BOX.replace(
            "normal = [0.0, 0.0, 1.0]",
            "normal = [0.0, 0.0, 1.0]\nfile = \"a.stl\"",
        ),
        &[],
    );
    has(&e, &["walls[0].file", "only a mesh wall"]);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A material's moduli under the Hooke law are noted as unused; under
/// Hertz, or without them, nothing is said.
#[test]
fn scenario_material_moduli_under_hooke_are_noted_unused() {
    let with = |law: &str, moduli: &str| {
        let mut text = BOX.replace("density = 2500.0\n", "material = \"glass\"\n");
        if !law.is_empty() {
            // Hertz: stiffer, so a shorter step
            text = text
                .replace("kn = 1.0e4\nks = 3.0e3\n", law)
                .replace("dt = 2e-5", "dt = 1e-6");
        }
        let text = text + &format!("\n[[materials]]\nname = \"glass\"\ndensity = 2500.0\n{moduli}");
        let loaded = Loaded::from_text("box.toml", &text, &[]).unwrap();
        let derived = loaded.prepare().unwrap().derived;
        // the JSON report carries the materials and their pairs
        assert_eq!(derived.materials[0].name, "glass");
        let pairs: Vec<_> = derived.pairs.iter().map(|r| (&r.a[..], &r.b[..])).collect();
        assert_eq!(pairs, [("glass", "glass"), ("glass", "wall")]);
        derived.notes
    };
    let notes = with("", "youngs_modulus = 6e10\n");
    assert!(
        notes
            .iter()
            .any(|n| n.contains("materials[0] (`glass`) are unused")),
        "{notes:?}"
    );
    assert!(with("", "").iter().all(|n| !n.contains("unused")));
    let hertz = "normal = \"hertz\"\nyoungs_modulus = 6e10\npoisson_ratio = 0.25\n";
    assert!(
        with(hertz, "youngs_modulus = 6e10\n")
            .iter()
            .all(|n| !n.contains("unused"))
    );
}
