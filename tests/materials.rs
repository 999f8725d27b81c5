//! Several materials: the pair tables a scenario's `[[materials]]` and
//! `[[contact.pairs]]` give, and impacts that follow them.
//!
//! Facts checked: head-on impacts A-A, A-B, B-B, A on a wall of material W
//! and B on a wall without material rebound with the restitution of their
//! pair (RD: measured restitution = e, 1 % as in `analytic_normal`); an
//! oblique impact in gross sliding takes the tangential impulse `mu_s` times
//! the normal one, with the pair's `mu_s`, given or mixed (2 %); pairs not
//! given mix as the geometric mean of the entries of each material with
//! itself, Hertz `E*`, `G*` of each pair from its two materials; one
//! `[[materials]]` entry gives the bits of the scenario without it; a
//! misnamed, duplicate or densityless material stops `scree check` with the
//! key named.

mod support;

use glam::DVec3;
use scree::contact::damping::beta_from_restitution;
use scree::contact::{Damping, PairCoeffs};
use scree::scenario::Loaded;
use scree::sim::Simulation;
use scree::state::Particles;
use scree::walls::WallSet;
use support::binary::{arg, failed_with, scree, scree_ok, stdout, tmpdir, write};
use support::scenarios::{BOX, edit};
use support::*;

const KN: f64 = 1.0e4;
/// Relative approach speed (m/s) of the head-on impacts.
const V_APPROACH: f64 = 0.2;

/// Two particle materials A, B and a wall material W; the floor (wall 0)
/// is of W, the ceiling (wall 1) of none. A-B and A-W are given, B-W is
/// mixed from B-B and W-W; B on the ceiling takes `[contact.wp]`.
const TWO: &str = r#"[run]
duration = 0.01
dt = 1e-6

[contact]
normal = "hooke"
damping = "rd"
rolling = "none"
twisting = false
kn = 1.0e4
ks = 4.0e3

[contact.pp]
restitution = 0.6
mu_s = 0.1

[contact.wp]
restitution = 0.4
mu_s = 0.15

[[materials]]
name = "A"
density = 2500.0

[[materials]]
name = "B"
density = 2500.0

[[materials]]
name = "W"

[[contact.pairs]]
materials = ["A", "A"]
restitution = 0.9
mu_s = 0.2

[[contact.pairs]]
materials = ["B", "B"]
restitution = 0.5
mu_s = 0.45

[[contact.pairs]]
materials = ["A", "B"]
restitution = 0.7
mu_s = 0.3

[[contact.pairs]]
materials = ["W", "A"]
restitution = 0.3
mu_s = 0.25

[[contact.pairs]]
materials = ["W", "W"]
restitution = 0.8
mu_s = 0.8

[[particles]]
count = 2
material = "A"
radius = { distribution = "fixed", value = 0.005 }
region = { kind = "box", min = [0.0, 0.0, 0.1], max = [0.1, 0.1, 0.2] }

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]
material = "W"

[[walls]]
name = "ceiling"
kind = "plane"
point = [0.0, 0.0, 1.0]
normal = [0.0, 0.0, -1.0]
"#;

const A: u16 = 0;
const B: u16 = 1;

fn loaded(text: &str) -> Loaded {
    Loaded::from_text("materials.toml", text, &[]).expect("the scenario builds")
}

/// `spheres` (centre, velocity, material) of radius [`RADIUS`] and density
/// [`DENSITY`] in the scenario's tables and walls, no gravity, at `dt`.
fn sim_of(l: &Loaded, spheres: &[(DVec3, DVec3, u16)], dt: f64) -> Simulation {
    let mut p = Particles::default();
    for (k, &(x, v, m)) in spheres.iter().enumerate() {
        p.push_sphere(k as u32, x, v, DVec3::ZERO, RADIUS, DENSITY);
        p.material[k] = m;
    }
    let mut params = l.setup.params;
    (params.dt, params.gravity, params.skin) = (dt, DVec3::ZERO, 0.1 * RADIUS);
    let walls = WallSet::new(l.setup.walls.clone());
    Simulation::with_tables(params, l.setup.law, l.setup.tables.clone(), p, walls)
}

/// RD contact duration (s) of effective mass `m_eff` and restitution `e`.
fn t_contact(m_eff: f64, e: f64) -> f64 {
    let beta = beta_from_restitution(e);
    std::f64::consts::PI / ((KN / m_eff).sqrt() * (1.0 - beta * beta).sqrt())
}

/// Head-on impact of materials `a` and `b` at [`V_APPROACH`], halfway up
/// the box: the measured restitution.
fn pair_restitution(l: &Loaded, (a, b): (u16, u16), e: f64) -> f64 {
    let m = sphere_mass(RADIUS, DENSITY);
    let dt = t_contact(0.5 * m, e) / 5000.0;
    let h = RADIUS * 1.005;
    let (z, v) = (0.5 * DVec3::Z, 0.5 * V_APPROACH * DVec3::X);
    let sim = sim_of(
        l,
        &[(z - h * DVec3::X, v, a), (z + h * DVec3::X, -v, b)],
        dt,
    );
    let imp = run_impact(sim, 1_000_000);
    -imp.v.x / imp.v_before.x
}

/// A sphere of material `m` onto the wall at `z0` (the floor, or the
/// ceiling from below), at [`V_APPROACH`] with tangential speed `v_t`:
/// the measured restitution and tangential over normal velocity change.
fn wall_impact(l: &Loaded, m: u16, floor: bool, v_t: f64, e: f64) -> (f64, f64) {
    let dt = t_contact(sphere_mass(RADIUS, DENSITY), e) / 5000.0;
    let (z, n) = if floor {
        (RADIUS * 1.01, DVec3::Z)
    } else {
        (1.0 - RADIUS * 1.01, -DVec3::Z)
    };
    let v0 = -V_APPROACH * n + v_t * DVec3::X;
    let imp = run_impact(
        sim_of(l, &[(DVec3::new(0.5, 0.5, z), v0, m)], dt),
        1_000_000,
    );
    let (vn0, vn1) = (imp.v_before.dot(n), imp.v.dot(n));
    let dvt = imp.v_before.x - imp.v.x;
    (-vn1 / vn0, dvt / (vn1 - vn0))
}

/// Each pair kind rebounds with its own restitution: A-A, A-B, B-B given,
/// A on the floor of W given, B on the floor mixed from B-B and W-W, B on
/// the ceiling (no material) `[contact.wp]`.
#[test]
fn impacts_rebound_with_the_restitution_of_their_pair() {
    let l = loaded(TWO);
    for (pair, e) in [((A, A), 0.9), ((A, B), 0.7), ((B, A), 0.7), ((B, B), 0.5)] {
        let got = pair_restitution(&l, pair, e);
        assert!(
            rel_err(got, e) < 0.01,
            "{pair:?}: restitution {got}, expected {e}"
        );
    }
    let mixed = (0.5f64 * 0.8).sqrt();
    for (m, floor, e) in [
        (A, true, 0.3),
        (B, true, mixed),
        (B, false, 0.4),
        (A, false, 0.4),
    ] {
        let (got, _) = wall_impact(&l, m, floor, 0.0, e);
        assert!(
            rel_err(got, e) < 0.01,
            "material {m} on the {}: restitution {got}, expected {e}",
            if floor { "floor" } else { "ceiling" }
        );
    }
}

/// In gross sliding (tangential speed well above `7/2 mu_s (1 + e)` times
/// the normal one) the tangential impulse is `mu_s` times the normal one:
/// A on W given (0.25), B on W mixed (`sqrt(0.45 * 0.8)`), B on the
/// ceiling `[contact.wp]` (0.15).
#[test]
fn oblique_impact_slides_with_the_pairs_friction() {
    let l = loaded(TWO);
    let mixed = (0.45f64 * 0.8).sqrt();
    let e_bw = (0.5f64 * 0.8).sqrt();
    for (m, floor, mu, e) in [
        (A, true, 0.25, 0.3),
        (B, true, mixed, e_bw),
        (B, false, 0.15, 0.4),
    ] {
        let (_, ratio) = wall_impact(&l, m, floor, 2.0, e);
        assert!(
            rel_err(ratio, mu) < 0.02,
            "material {m}: tangential/normal impulse {ratio}, mu_s {mu}"
        );
    }
}

/// The tables: given pairs as given, A-A with B-B mixed as geometric
/// means, pairs with a material without entries `[contact.pp]`; `scree
/// check` names where each came from.
#[test]
fn pairs_not_given_mix_as_geometric_means() {
    let text = edit(
        &edit(
            TWO,
            "[[contact.pairs]]\nmaterials = [\"A\", \"B\"]\nrestitution = 0.7\nmu_s = 0.3\n",
            "",
        ),
        "[[materials]]\nname = \"W\"\n",
        "[[materials]]\nname = \"W\"\n\n[[materials]]\nname = \"C\"\ndensity = 1000.0\n",
    );
    let text = edit(
        &text,
        "materials = [\"B\", \"B\"]\nrestitution = 0.5\nmu_s = 0.45\n",
        "materials = [\"B\", \"B\"]\nrestitution = 0.5\nmu_s = 0.45\nmu_r = 0.2\nmu_t = 0.05\nmu_v = 0.5\n",
    );
    let text = edit(
        &text,
        "materials = [\"A\", \"A\"]\nrestitution = 0.9\nmu_s = 0.2\n",
        "materials = [\"A\", \"A\"]\nrestitution = 0.9\nmu_s = 0.2\nmu_r = 0.05\nmu_t = 0.2\nmu_v = 2.0\n",
    );
    let l = loaded(&text);
    let t = &l.setup.tables;
    assert_eq!(l.setup.material_index("C"), Some(3));
    assert_eq!(l.setup.materials[3].density, Some(1000.0));
    assert_eq!(l.setup.materials[2].density, None);
    let ab = t.pp(A, B);
    assert_eq!(ab, t.pp(B, A));
    let g = |x: f64, y: f64| (x * y).sqrt();
    assert_eq!(ab.beta, beta_from_restitution(g(0.9, 0.5)));
    assert_eq!(
        [ab.mu_s, ab.mu_r, ab.mu_t, ab.mu_v],
        [g(0.2, 0.45), g(0.05, 0.2), g(0.2, 0.05), g(2.0, 0.5)]
    );
    assert_eq!((ab.kn, ab.ks), (KN, 4.0e3));
    // C has no entry: its pairs take [contact.pp]
    let c = t.pp(A, 3);
    assert_eq!((c.beta, c.mu_s), (beta_from_restitution(0.6), 0.1));
    let o = scree_ok(&[
        "check",
        arg(&write(&tmpdir("materials", "mix"), "m.toml", &text)),
    ]);
    let out = stdout(&o);
    assert!(out.contains("material 2 `W`: no density"), "{out}");
    assert!(out.contains("pair A - B: restitution 0.6708"), "{out}");
    assert!(out.contains("(mixed)") && out.contains("(given)") && out.contains("(default)"));
}

/// Hertz: each pair's `E*`, `G*` from its two materials' moduli (a
/// material without its own takes `[contact]`'s), a wall without material
/// from `wall_youngs_modulus` / `wall_poisson_ratio`; the shortest contact
/// duration over all pairs is the stiffest pair's.
#[test]
fn hertz_moduli_per_pair() {
    let text = edit(
        &edit(
            TWO,
            "kn = 1.0e4\nks = 4.0e3\n",
            "normal = \"hertz\"\nyoungs_modulus = 1e8\npoisson_ratio = 0.3\nwall_youngs_modulus = 2e11\nwall_poisson_ratio = 0.25\n",
        ),
        "normal = \"hooke\"\n",
        "",
    );
    let text = edit(
        &text,
        "name = \"B\"\ndensity = 2500.0\n",
        "name = \"B\"\ndensity = 2500.0\nyoungs_modulus = 5e9\npoisson_ratio = 0.2\n",
    );
    let l = loaded(&text);
    let t = &l.setup.tables;
    let (ea, eb, ew) = ((1e8, 0.3), (5e9, 0.2), (2e11, 0.25));
    let es = |x: (f64, f64), y: (f64, f64)| scree::contact::effective_youngs(x.0, x.1, y.0, y.1);
    let gs = |x: (f64, f64), y: (f64, f64)| scree::contact::effective_shear(x.0, x.1, y.0, y.1);
    assert_eq!(t.pp(A, B).e_star, es(ea, eb));
    assert_eq!(t.pp(A, B).g_star, gs(ea, eb));
    assert_eq!(t.pp(B, B).e_star, es(eb, eb));
    // the floor is of W (the [contact] moduli), the ceiling of none
    assert_eq!(t.wp(B, 0).e_star, es(eb, ea));
    assert_eq!(t.wp(B, 1).e_star, es(eb, ew));
    assert_eq!(t.wp(A, 1).g_star, gs(ea, ew));
}

/// A run of the box scenario with one `[[materials]]` entry of its density
/// has the bits of the box without materials, frame by frame.
#[test]
fn one_material_gives_the_bits_of_no_materials() {
    let old = BOX.to_string();
    let new = edit(
        &edit(BOX, "density = 2500.0\n", "material = \"grain\"\n"),
        "[[particles]]",
        "[[materials]]\nname = \"grain\"\ndensity = 2500.0\n\n[[particles]]",
    );
    let run = |text: &str| {
        let mut sim = loaded(text).prepare().expect("placed").sim;
        let mut touched = 0;
        // 0.16 s: the box falls onto the floor and piles up
        for _ in 0..8000 {
            sim.step();
            touched += sim.last.contacts;
        }
        assert!(touched > 1000, "{touched} contacts");
        state_bits(&sim)
    };
    assert_same_bits(&run(&old), &run(&new), "one material");
}

/// `scree check` of the two-material scenario with `edits`: exits 2 with
/// every one of `expect` in its message.
fn refused(tag: &str, edits: &[(&str, &str)], expect: &[&str]) {
    let text = edits
        .iter()
        .fold(TWO.to_string(), |t, (a, b)| edit(&t, a, b));
    let f = write(&tmpdir("materials", tag), "m.toml", &text);
    let e = failed_with(&scree(&["check", arg(&f)]), 2);
    for x in expect {
        assert!(e.contains(x), "{tag}: {x:?} not in\n{e}");
    }
}

#[test]
fn unknown_material_is_named_with_a_suggestion() {
    refused(
        "unknown",
        &[("count = 2\nmaterial = \"A\"", "count = 2\nmaterial = \"b\"")],
        &[
            "`particles[0].material`",
            "\"b\"",
            "\"A\", \"B\", \"W\"",
            "did you mean `B`",
        ],
    );
    refused(
        "unknown-wall",
        &[(
            "material = \"W\"\n\n[[walls]]",
            "material = \"w\"\n\n[[walls]]",
        )],
        &["`walls[0].material`", "did you mean `W`"],
    );
    refused(
        "unknown-pair",
        &[("materials = [\"W\", \"A\"]", "materials = [\"W\", \"a\"]")],
        &["`contact.pairs[3].materials[1]`", "did you mean `A`"],
    );
}

#[test]
fn duplicate_bad_or_densityless_materials_are_refused() {
    refused(
        "duplicate",
        &[("name = \"B\"\ndensity", "name = \"A\"\ndensity")],
        &["`materials[1].name`", "earlier material"],
    );
    refused(
        "bad-name",
        &[("name = \"B\"\ndensity", "name = \"B 2\"\ndensity")],
        &["`materials[1].name`", "letters, digits"],
    );
    refused(
        "no-density",
        &[("count = 2\nmaterial = \"A\"", "count = 2\nmaterial = \"W\"")],
        &["`particles[0].material`", "no density"],
    );
    refused(
        "both",
        &[(
            "count = 2\nmaterial = \"A\"",
            "count = 2\nmaterial = \"A\"\ndensity = 1.0",
        )],
        &["`particles[0].density`", "exactly one"],
    );
    refused(
        "negative",
        &[(
            "name = \"B\"\ndensity = 2500.0",
            "name = \"B\"\ndensity = -1.0",
        )],
        &["`materials[1].density`", "out of range"],
    );
    refused(
        "poisson",
        &[("name = \"W\"\n", "name = \"W\"\npoisson_ratio = 0.5\n")],
        &["`materials[2].poisson_ratio`", "(-1, 0.5)"],
    );
    // Hertz without the moduli a material defaults to: refused, not a panic
    refused(
        "hertz-moduli",
        &[
            ("normal = \"hooke\"", "normal = \"hertz\""),
            ("kn = 1.0e4\nks = 4.0e3\n", ""),
        ],
        &["`contact.youngs_modulus`", "missing"],
    );
    refused(
        "pair-twice",
        &[("materials = [\"W\", \"A\"]", "materials = [\"B\", \"A\"]")],
        &["`contact.pairs[3].materials`", "earlier entry"],
    );
}

/// Pair coefficients in a plain simulation: the tables of [`Simulation::new`]
/// are the one material's.
#[test]
fn simulation_new_is_one_material() {
    let c = PairCoeffs::hooke(KN, 4e3, 0.5);
    let sim = ImpactBuilder::head_on(RADIUS, DENSITY)
        .velocity(0.1 * DVec3::X)
        .law(hooke_law(Damping::Rd))
        .coeffs(c)
        .build();
    assert_eq!(sim.tables.materials(), 1);
    assert_eq!(sim.tables.pp(0, 0), &c);
    assert!(sim.tables.single_pp() && sim.tables.single_wp());
}

/// Two materials whose every pair takes the defaults run the force pass's
/// mixed path (each batch's lanes from its pairs' tables, gathered where
/// they differ) on tables of equal values: the bits of the same particles
/// as one material, on one thread and on two.
#[test]
fn two_materials_of_equal_coefficients_give_the_bits_of_one() {
    let block = "[[particles]]\ncount = 40\ndensity = 2500.0\n\
        radius = { distribution = \"uniform\", min = 0.004, max = 0.005 }\n\
        region = { kind = \"box\", min = [0.0, 0.0, 0.0], max = [0.1, 0.1, 0.1] }\n";
    let groups = |two: bool| {
        let mut t = String::from("[[materials]]\nname = \"A\"\ndensity = 2500.0\n\n");
        if two {
            t.push_str("[[materials]]\nname = \"B\"\ndensity = 2500.0\n\n");
        }
        for m in ["A", if two { "B" } else { "A" }] {
            let g = block.replace("count = 40\ndensity = 2500.0", "count = 20");
            t.push_str(&g.replace(
                "[[particles]]\n",
                &format!("[[particles]]\nmaterial = \"{m}\"\n"),
            ));
        }
        edit(BOX, block, &t)
    };
    let run = |text: &str, threads: usize| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut sim = loaded(text).prepare().expect("placed").sim;
            sim.tuning.parallel_min_pairs = 0;
            let mut touched = 0;
            for _ in 0..8000 {
                sim.step();
                touched += sim.last.contacts;
            }
            assert!(touched > 1000, "{touched} contacts");
            (sim.tables.single_pp(), state_bits(&sim))
        })
    };
    let (single, one) = run(&groups(false), 1);
    assert!(single);
    for threads in [1, 2] {
        let (single, two) = run(&groups(true), threads);
        assert!(!single);
        assert_same_bits(&one, &two, &format!("two materials, {threads} threads"));
    }
}

/// Steps `sim` through one round of simultaneous contacts (they start and
/// end together).
fn through_contact(sim: &mut Simulation) {
    let mut touched = false;
    for _ in 0..1_000_000 {
        sim.step();
        if sim.last.contacts > 0 {
            touched = true;
        } else if touched {
            return;
        }
    }
    panic!("the contacts did not start and end");
}

/// Four head-on pairs side by side (A-A, A-B, B-B, B-A), and four spheres
/// onto the floor (A, B, A, B), meet at the same step: each batch of the
/// packed kernel holds lanes of different tables, and each pair still
/// rebounds with its own restitution.
#[test]
fn a_batch_of_different_pairs_keeps_each_pairs_restitution() {
    let l = loaded(TWO);
    let m = sphere_mass(RADIUS, DENSITY);
    let dt = t_contact(0.5 * m, 0.5) / 5000.0;
    let pairs = [(A, A, 0.9), (A, B, 0.7), (B, B, 0.5), (B, A, 0.7)];
    let h = RADIUS * 1.005;
    let v = 0.5 * V_APPROACH * DVec3::X;
    let mut spheres = Vec::new();
    for (k, &(a, b, _)) in pairs.iter().enumerate() {
        let c = DVec3::new(0.5, 0.1 + 0.05 * k as f64, 0.5);
        spheres.extend([(c - h * DVec3::X, v, a), (c + h * DVec3::X, -v, b)]);
    }
    let mut sim = sim_of(&l, &spheres, dt);
    through_contact(&mut sim);
    let p = &sim.state.particles;
    for (k, &(a, b, e)) in pairs.iter().enumerate() {
        let got = -(p.v[2 * k] - p.v[2 * k + 1]).x / V_APPROACH;
        assert!(rel_err(got, e) < 0.01, "{a}-{b}: {got}, expected {e}");
    }
    let on_floor = [
        (A, 0.3),
        (B, (0.5f64 * 0.8).sqrt()),
        (A, 0.3),
        (B, (0.5f64 * 0.8).sqrt()),
    ];
    let z = RADIUS * 1.01;
    let spheres: Vec<_> = (0..4)
        .map(|k| {
            let x = DVec3::new(0.1 + 0.05 * k as f64, 0.5, z);
            (x, -V_APPROACH * DVec3::Z, on_floor[k].0)
        })
        .collect();
    let mut sim = sim_of(&l, &spheres, t_contact(m, 0.3) / 5000.0);
    through_contact(&mut sim);
    for (k, &(mat, e)) in on_floor.iter().enumerate() {
        let got = sim.state.particles.v[k].z / V_APPROACH;
        assert!(
            rel_err(got, e) < 0.01,
            "material {mat} on W: {got}, expected {e}"
        );
    }
}
