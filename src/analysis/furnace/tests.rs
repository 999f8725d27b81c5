//! The furnace metrics on synthetic runs of known layers.

use super::*;
use crate::furnace::{BatchInfo, Layout, Ring};
use glam::DVec3;
use std::f64::consts::PI;

const R: f64 = 0.01;
const COKE: u16 = 0;
const ORE: u16 = 1;
const STOCK: u16 = 2;
const STRAY: u16 = 3;
/// Densities (kg/m^3) of coke, ore, the stock bed and a material no batch has.
const DENSITIES: [f64; 4] = [1050.0, 3500.0, 2000.0, 1000.0];

fn batch(name: &str, material: u16, material_name: &str, start: f64, end: f64) -> BatchInfo {
    BatchInfo {
        name: name.into(),
        material,
        material_name: material_name.into(),
        mass: 0.0,
        feed_start: start,
        feed_end: end,
        rings: vec![Ring {
            tilt_deg: 30.0,
            rotations: 1.0,
            start,
            end,
        }],
    }
}

fn layout() -> Layout {
    Layout {
        stock_level: 0.0,
        throat_radius: 0.45,
        pivot: DVec3::new(0.0, 0.0, 2.0),
        chute_length: 0.5,
        chute_wall: "chute".into(),
        rpm: 10.0,
        batches: vec![
            batch("c1", COKE, "coke", 1.0, 4.0),
            batch("o1", ORE, "sinter", 10.0, 14.0),
        ],
    }
}

/// A frame being built.
#[derive(Default)]
struct Build {
    f: Frame,
}

impl Build {
    fn push(&mut self, x: DVec3, v: DVec3, material: u16) {
        self.f.id.push(self.f.x.len() as u32);
        self.f.x.push(x);
        self.f.v.push(v);
        self.f.w.push(DVec3::ZERO);
        self.f.radius.push(R);
        self.f.material.push(material);
    }

    /// `layers` lattice layers of spheres of radius [`R`] inside the
    /// throat, from height `z0` (m) up.
    fn layers(&mut self, z0: f64, layers: usize, material: u16) {
        let n = (0.45 / (2.0 * R)) as i64 + 1;
        for l in 0..layers {
            for i in -n..n {
                for j in -n..n {
                    let (x, y) = ((2 * i + 1) as f64 * R, (2 * j + 1) as f64 * R);
                    if x.hypot(y) < 0.45 {
                        self.push(
                            DVec3::new(x, y, z0 + R + 2.0 * R * l as f64),
                            DVec3::ZERO,
                            material,
                        );
                    }
                }
            }
        }
    }
}

/// The frames of a run: a stock bed one sphere deep with its top at the
/// stock level (t = 0); 6 layers of coke (0.12 m) with 3 coke spheres in
/// the air and 2 on the chute (t = 5, 9); 4 layers of ore (0.08 m) on top,
/// with a coke sphere first seen during the ore batch and one of a
/// material no batch has, both in the air (t = 15, 19). Ids follow the
/// order of creation, so a particle keeps its id from frame to frame.
fn frames() -> (Vec<f64>, Vec<Frame>, usize) {
    let mut b = Build::default();
    b.layers(-2.0 * R, 1, STOCK);
    let columns = b.f.len();
    let f0 = b.f.clone();
    b.layers(0.0, 6, COKE);
    for k in 0..3 {
        b.push(
            DVec3::new(0.1 * k as f64, 0.0, 1.0),
            DVec3::new(1.0, 0.0, -3.0),
            COKE,
        );
    }
    for k in 0..2 {
        b.push(
            DVec3::new(0.1 + 0.05 * k as f64, 0.0, 1.8),
            DVec3::ZERO,
            COKE,
        );
    }
    let f1 = b.f.clone();
    b.layers(12.0 * R, 4, ORE);
    b.push(DVec3::new(0.2, 0.0, 1.2), DVec3::new(0.0, 0.0, -2.0), COKE);
    b.push(DVec3::new(0.0, 0.2, 1.2), DVec3::new(0.0, 0.0, -2.0), STRAY);
    let f2 = b.f;
    let times = vec![0.0, 5.0, 9.0, 15.0, 19.0];
    (times, vec![f0, f1.clone(), f1, f2.clone(), f2], columns)
}

/// `time, chute_tz, chute_power` every second: -2 N m while coke is fed
/// (to 9 s), -5 N m after.
fn series() -> Table {
    let mut s = String::from("time,chute_tz,chute_power\n");
    for k in 0..20 {
        let tz = if k < 10 { -2.0 } else { -5.0 };
        s.push_str(&format!("{k},{tz},{}\n", 1.0 + k as f64));
    }
    Table::parse(&s).unwrap()
}

fn run() -> (FurnaceMetrics, usize) {
    let (times, frames, columns) = frames();
    let m = metrics(
        &layout(),
        &DENSITIES,
        9.81,
        &times,
        |k| {
            let mut f = frames[k].clone();
            f.time = times[k];
            Ok(f)
        },
        &series(),
        &Options::default(),
    )
    .unwrap();
    (m, columns)
}

#[test]
fn batches_take_the_particles_of_their_material_and_feed() {
    let mut b = layout().batches;
    b.push(batch("c2", COKE, "coke", 20.0, 25.0));
    // inserted during c1, or written late (before c2 starts): c1
    assert_eq!(batch_of(&b, COKE, 1.0), Some(0));
    assert_eq!(batch_of(&b, COKE, 12.0), Some(0));
    assert_eq!(batch_of(&b, COKE, 20.0), Some(2));
    assert_eq!(batch_of(&b, ORE, 9.9), None);
    assert_eq!(batch_of(&b, ORE, 30.0), Some(1));
    assert_eq!(batch_of(&b, STRAY, 12.0), None);
    // coke by name, or by an explicit list
    let o = Options::default();
    assert!(is_coke(&b[0], &o) && !is_coke(&b[1], &o));
    let listed = Options {
        coke_materials: Some(vec!["sinter".into()]),
        ..o
    };
    assert!(!is_coke(&b[0], &listed) && is_coke(&b[1], &listed));
    // end frames: the last before the next feed, else the last; none for
    // a batch without a frame after its start
    let times = [0.0, 5.0, 9.0, 10.0, 15.0, 22.0];
    assert_eq!(end_frames(&b, &times), vec![Some(2), Some(4), Some(5)]);
    assert_eq!(end_frames(&b, &[0.0, 5.0]), vec![Some(1), None, None]);
}

#[test]
fn a_layered_charge_returns_its_layers_ratios_and_counts() {
    let (m, columns) = run();
    assert_eq!(m.initial_bed_particles, columns);
    assert_eq!(m.unassigned_particles, 1);
    // bins twice the burden's mean diameter
    assert!(
        (m.bin_width_m / (4.0 * R) - 1.0).abs() < 1e-9,
        "{}",
        m.bin_width_m
    );
    assert_eq!(m.bin_radius_m.len(), 12);
    let (c, o) = (&m.batches[0], &m.batches[1]);
    assert_eq!((c.kind.as_str(), o.kind.as_str()), ("coke", "ore"));
    assert_eq!((c.end_time_s, o.end_time_s), (Some(9.0), Some(19.0)));
    // charged: the lattice, the 5 stream spheres and the late one
    assert_eq!(c.particles_charged, 6 * columns + 6);
    assert_eq!(c.particles_burden, 6 * columns);
    assert_eq!(o.particles_charged, 4 * columns);
    let sphere = |rho: f64| 4.0 / 3.0 * PI * R.powi(3) * rho;
    let cm = 6.0 * columns as f64 * sphere(1050.0);
    assert!((c.burden_mass_kg / cm - 1.0).abs() < 1e-12);
    assert!((c.sector_mass_kg.iter().sum::<f64>() / cm - 1.0).abs() < 1e-12);
    assert!((c.mass_by_radius_kg.iter().sum::<f64>() / cm - 1.0).abs() < 1e-12);
    // the lattice's tops are exact: heights and thicknesses to rounding
    for i in 0..12 {
        let h = |b: &BatchMetrics| b.profile.height_m[i].unwrap();
        assert!(
            (h(c) - 0.12).abs() < 1e-12,
            "coke surface in bin {i}: {}",
            h(c)
        );
        assert!(
            (h(o) - 0.20).abs() < 1e-12,
            "ore surface in bin {i}: {}",
            h(o)
        );
        assert!((c.layer_thickness_m[i].unwrap() - 0.12).abs() < 1e-12);
        assert!((o.layer_thickness_m[i].unwrap() - 0.08).abs() < 1e-12);
        let t = m.ore_coke.oc_thickness_ratio[i].unwrap();
        assert!(
            (t - 0.08 / 0.12).abs() < 1e-9,
            "O/C by thickness {t} in bin {i}"
        );
        // the same columns in both layers: (3500 * 4) / (1050 * 6)
        let r = m.ore_coke.oc_mass_ratio[i].unwrap();
        assert!(
            (r - 3500.0 * 4.0 / (1050.0 * 6.0)).abs() < 1e-9,
            "O/C by mass {r}"
        );
        // one size: no segregation
        assert!(c.segregation_index[i].unwrap().abs() < 1e-12);
        assert!((c.mean_diameter_m[i].unwrap() - 2.0 * R).abs() < 1e-15);
    }
    assert_eq!(m.ore_coke.ore_batches, vec!["o1".to_string()]);
    // chute: -2 N m over 1-9 s, -5 N m over 10-19 s; 10 rpm
    let w = 10.0 * 2.0 * PI / 60.0;
    assert_eq!((c.chute.rows, o.chute.rows), (9, 10));
    assert_eq!(c.chute.torque_axis_nm, Some(-2.0));
    assert!((o.chute.spin_power_w.unwrap() - 5.0 * w).abs() < 1e-12);
    assert_eq!(c.chute.drive_power_w, Some(6.0));
    // frames 4 s apart: too sparse for landing radii, and it says so
    assert_eq!(c.frame_interval_s, Some(4.0));
    assert!(
        m.notes
            .iter()
            .any(|n| n.contains("`c1`") && n.contains("landing radii need"))
    );
    // the JSON reads back; an empty bin would be null, not zero
    let json = serde_json::to_string(&m).unwrap();
    let back: FurnaceMetrics = serde_json::from_str(&json).unwrap();
    assert_eq!(back.batches[1].particles_charged, o.particles_charged);
    let v: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert!(v["batches"][0]["rings"][0]["landing_radius_mean_m"].is_null());
    let t = table(&m);
    assert!(
        t.contains("batch `o1` (sinter, ore)") && t.contains("O/C by mass"),
        "{t}"
    );
}

#[test]
fn bad_input_is_refused_with_the_key() {
    let (times, frames, _) = frames();
    let read = |k: usize| Ok(frames[k].clone());
    let no_density = metrics(
        &layout(),
        &[1050.0],
        9.81,
        &times,
        read,
        &series(),
        &Options::default(),
    );
    let e = no_density.unwrap_err().to_string();
    assert!(
        e.contains("`o1`") && e.contains("sinter") && e.contains("density"),
        "{e}"
    );
    let bad = Options {
        bin_width: Some(-1.0),
        ..Options::default()
    };
    let e = metrics(&layout(), &DENSITIES, 9.81, &times, read, &series(), &bad).unwrap_err();
    assert!(e.to_string().contains("bin width"), "{e}");
    let mut empty = layout();
    empty.batches.clear();
    let e = metrics(
        &empty,
        &DENSITIES,
        9.81,
        &times,
        read,
        &series(),
        &Options::default(),
    );
    assert!(e.unwrap_err().to_string().contains("no batch"));
}

/// A run directory written with the library's own writers (frames, index,
/// series, summary) reads back to the same metrics, and the figures draw.
#[test]
fn a_run_directory_reads_back_and_draws() {
    use crate::output::{Pvd, test_dir, vtu};
    use crate::state::Particles;
    let dir = test_dir("furnace_rundir");
    let (times, frames, _) = frames();
    let mut pvd = Pvd::new(&dir.join("particles.pvd"));
    for (k, f) in frames.iter().enumerate() {
        let mut p = Particles::default();
        for i in 0..f.len() {
            let m = f.material[i];
            p.push_sphere(
                f.id[i],
                f.x[i],
                f.v[i],
                f.w[i],
                f.radius[i],
                DENSITIES[m as usize],
            );
            p.material[i] = m;
        }
        let name = format!("p_{k}.vtu");
        vtu::write_particles(&dir.join(&name), &p).unwrap();
        pvd.add(times[k], &name).unwrap();
    }
    let s = series();
    let mut csv = s.names.join(",") + "\n";
    for k in 0..s.rows() {
        let row: Vec<String> = s.columns.iter().map(|c| c[k].to_string()).collect();
        csv += &(row.join(",") + "\n");
    }
    std::fs::write(dir.join("series.csv"), csv).unwrap();
    let scenario = r#"[run]
duration = 20.0
dt = 1e-4
gravity = [0.0, 0.0, -9.81]

[contact]
normal = "hooke"
damping = "rd"
rolling = "none"
twisting = false
kn = 1.0e4
ks = 4.0e3

[contact.pp]
restitution = 0.5
mu_s = 0.5

[contact.wp]
restitution = 0.5
mu_s = 0.5

[[materials]]
name = "coke"
density = 1050.0

[[materials]]
name = "sinter"
density = 3500.0

[[materials]]
name = "stock"
density = 2000.0

[[materials]]
name = "stray"
density = 1000.0

[[particles]]
count = 1
material = "coke"
radius = { distribution = "fixed", value = 0.01 }
region = { kind = "box", min = [0.0, 0.0, 0.1], max = [0.1, 0.1, 0.2] }

[[walls]]
name = "floor"
kind = "plane"
point = [0.0, 0.0, -0.02]
normal = [0.0, 0.0, 1.0]
"#;
    let loaded = crate::scenario::Loaded::from_text("furnace.toml", scenario, &[]).unwrap();
    let summary = serde_json::json!({ "scenario": loaded.resolved });
    std::fs::write(dir.join("summary.json"), summary.to_string()).unwrap();
    let run = RunDir::open(&dir).unwrap();
    let m = of_run(&run, &layout(), &Options::default()).unwrap();
    assert_eq!(m, self::run().0);
    let figs = crate::render::furnace::figures(&run, &m, &dir).unwrap();
    assert_eq!(figs.len(), 4);
    for f in figs {
        let b = std::fs::read(&f).unwrap();
        assert!(
            b.len() > 1000 && b.starts_with(b"\x89PNG"),
            "{}",
            f.display()
        );
    }
}
