//! The furnace metrics on frames of a real run: two batches, coke then
//! ore, each a dilute stream thrown from a disk face with a horizontal
//! speed onto a floor (the stock level), run by `scree run` and measured
//! with a furnace layout built by hand (a chute of tilt 0 whose tip is at
//! the face, so each particle leaves "the chute" at the face).
//!
//! Facts checked: every particle of a batch is assigned to it (the
//! counts match `particles_inserted` in `series.csv`); the landing radius
//! of each batch's ring is where a point thrown from the face lands with
//! its centre one radius above the floor, averaged over the face, within
//! 1 % (the frames are 5 ms apart, the fall takes 0.24 s; a particle that
//! lands on an earlier one stops a diameter higher, 0.9 % short, and one
//! struck by a neighbour on the floor lands off its path); every particle
//! is seen in flight; the coke at rest at the end of its batch is all
//! burden, with the run's own mass of coke to rounding.

mod support;

use glam::DVec3;
use scree::analysis::RunDir;
use scree::analysis::furnace::{Options, of_run};
use scree::furnace::{BatchInfo, Layout, Ring};
use support::binary::{arg, scree_ok, tmpdir, write};

/// Coke from 0 to 0.15 s at 1 m/s outwards, ore from 0.8 to 0.95 s at
/// 1.5 m/s, both 1 m/s downwards from a disk at z = 0.52 m centred at
/// x = 0.1 m; floor at z = 0.
const STREAMS: &str = r#"[run]
duration = 1.4
dt = 5e-6
seed = 7

[contact]
kn = 1.0e4
ks = 5.0e3
damping = "rd"          # restitution as given: the landed particles stay put
rolling = "epsd"
eta_r = 1.0

[contact.pp]
restitution = 0.05
mu_s = 0.5
mu_r = 0.5

[contact.wp]
restitution = 0.05
mu_s = 0.5
mu_r = 0.5

[output]
series_interval = 0.01
frame_interval = 0.005

[[materials]]
name = "coke"
density = 1050.0

[[materials]]
name = "sinter"
density = 3500.0

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, 0.0]
normal = [0.0, 0.0, 1.0]

[[inflows]]
name = "c1"
material = "coke"
particle_rate = 200.0
start = 0.0
stop = 0.15
velocity = [1.0, 0.0, -1.0]
radius = { distribution = "uniform", min = 0.0024, max = 0.0026 }
face = { kind = "disk", center = [0.1, 0.0, 0.52], normal = [0.0, 0.0, -1.0], radius = 0.02 }

[[inflows]]
name = "o1"
material = "sinter"
particle_rate = 200.0
start = 0.8
stop = 0.95
velocity = [1.5, 0.0, -1.0]
radius = { distribution = "uniform", min = 0.0024, max = 0.0026 }
face = { kind = "disk", center = [0.1, 0.0, 0.52], normal = [0.0, 0.0, -1.0], radius = 0.02 }
"#;

fn batch(name: &str, material: u16, material_name: &str, start: f64, end: f64) -> BatchInfo {
    BatchInfo {
        name: name.into(),
        material,
        material_name: material_name.into(),
        mass: 0.0,
        feed_start: start,
        feed_end: end,
        // the ring's window runs past the feed by the time from the face
        // to the tip's level
        rings: vec![Ring {
            tilt_deg: 0.0,
            rotations: 1.0,
            start,
            end: end + 0.1,
        }],
    }
}

/// Where a sphere of radius `r` (m) thrown from the face at `(x, y)` at
/// `(u, 0, -1)` m/s has its centre at `z = r`: the inflow places a
/// centre one radius inside the face, at `z = 0.52 - r`.
fn thrown(x: f64, y: f64, u: f64, r: f64) -> f64 {
    let (g, h, w) = (9.81, 0.52 - 2.0 * r, 1.0);
    let t = (-w + (w * w + 2.0 * g * h).sqrt()) / g;
    (x + u * t).hypot(y)
}

/// The mean of [`thrown`] over the disk face (radius 0.02 m at x = 0.1 m).
fn thrown_mean(u: f64) -> f64 {
    let (mut sum, mut n) = (0.0, 0);
    for i in -40..=40 {
        for j in -40..=40 {
            let (dx, dy) = (i as f64 * 5e-4, j as f64 * 5e-4);
            if dx.hypot(dy) <= 0.02 {
                sum += thrown(0.1 + dx, dy, u, 0.0025);
                n += 1;
            }
        }
    }
    sum / n as f64
}

#[test]
fn streams_land_where_they_are_thrown_and_batches_keep_their_particles() {
    let dir = tmpdir("furnace_analyze", "streams");
    let sc = write(&dir, "streams.toml", STREAMS);
    let out = dir.join("run");
    scree_ok(&["run", arg(&sc), "--out", arg(&out), "--threads", "2", "-q"]);
    let run = RunDir::open(&out).unwrap();
    let layout = Layout {
        stock_level: 0.0,
        throat_radius: 0.6,
        pivot: DVec3::new(0.0, 0.0, 1.0),
        chute_length: 0.5 - 0.02,
        chute_wall: "chute".into(),
        rpm: 0.0,
        batches: vec![
            batch("c1", 0, "coke", 0.0, 0.15),
            batch("o1", 1, "sinter", 0.8, 0.95),
        ],
    };
    let m = of_run(&run, &layout, &Options::default()).unwrap();
    let col = |n: &str| run.series.column(n).unwrap();
    let (t, inserted) = (col("time"), col("particles_inserted"));
    let at = |s: f64| inserted[t.iter().rposition(|&x| x <= s).unwrap()] as usize;
    let (c, o) = (&m.batches[0], &m.batches[1]);
    assert_eq!(c.particles_charged, at(0.7), "{m:?}");
    assert_eq!(o.particles_charged, at(1.4) - at(0.7));
    assert!(c.particles_charged >= 25, "{}", c.particles_charged);
    assert_eq!((m.initial_bed_particles, m.unassigned_particles), (0, 0));
    for (b, u) in [(c, 1.0), (o, 1.5)] {
        let ring = &b.rings[0];
        assert_eq!(ring.particles, b.particles_charged, "{}: {ring:?}", b.name);
        assert_eq!(ring.seen_in_flight, ring.particles);
        let (got, want) = (ring.landing_radius_mean_m.unwrap(), thrown_mean(u));
        assert!(
            (got / want - 1.0).abs() < 0.01,
            "{}: lands at {got} m, thrown to {want} m",
            b.name
        );
        // the spread is the face's: at most its radius
        assert!(ring.landing_radius_std_m.unwrap() < 0.02);
        assert!(b.frame_interval_s.unwrap() <= 0.005 + 1e-9);
    }
    // at rest by the end of the coke batch: all of it is burden, with the
    // mass the run has of the material
    assert_eq!(c.particles_burden, c.particles_charged);
    let coke =
        col("mass_in_system_coke")[t.iter().rposition(|&x| x <= c.end_time_s.unwrap()).unwrap()];
    assert!(
        (c.burden_mass_kg / coke - 1.0).abs() < 1e-12,
        "{} vs {coke}",
        c.burden_mass_kg
    );
    let figs = scree::render::furnace::figures(&run, &m, &out).unwrap();
    assert_eq!(figs.len(), 4);
    assert!(figs.iter().all(|f| f.is_file()));
    // no chute wall in this run: no torque, and no note about frames
    assert_eq!(c.chute.torque_axis_nm, None);
    assert!(
        m.notes.iter().all(|n| !n.contains("landing radii need")),
        "{:?}",
        m.notes
    );
}
