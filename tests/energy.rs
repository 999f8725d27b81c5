//! The energy audit against closed forms (each mechanism's dissipation),
//! its closure over drum and ledge runs, the drum's balanced torque
//! against the bed's angular momentum, and what the audit must not do:
//! change a bit of the trajectory, or depend on the thread count.

mod support;

use glam::DVec3;
use scree::contact::{Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use scree::energy::EnergyAudit;
use scree::scenario::Loaded;
use scree::sim::Simulation;
use support::binary::{arg, scree_ok, tmpdir, write};
use support::*;

fn audit(sim: &Simulation) -> &EnergyAudit {
    sim.last.energy.as_ref().expect("the audit is on")
}

/// Closure (J) of the audit now.
fn closure(sim: &Simulation) -> f64 {
    audit(sim).closure(ke(&sim.state.particles), sim.potential_energy())
}

/// Energy turned over (J): dissipated plus the magnitudes of the work done.
fn turnover(sim: &Simulation) -> f64 {
    let a = audit(sim);
    a.dissipated_total()
        + a.work_walls.iter().map(|w| w.abs()).sum::<f64>()
        + a.work_unbalanced.abs()
}

/// Head-on impact of two spheres, RD (eq. 26): the normal dashpot takes
/// `m* v^2 (1 - e^2) / 2` of the relative approach speed `v` (the kinetic
/// energy lost), `e` the restitution the damping ratio is set from (eq. 3;
/// 1 % for the discrete step). NRD (eq. 27) takes the same with its own,
/// measured `e`. Nothing else dissipates (no friction).
#[test]
fn head_on_impact_dissipates_in_the_normal_dashpot() {
    let (r, rho, v) = (0.005, 2500.0, 0.5);
    let m_eff = 0.5 * sphere_mass(r, rho);
    for (damping, e) in [(Damping::Rd, 0.5), (Damping::Nrd, 0.5), (Damping::Rd, 0.9)] {
        let imp = ImpactBuilder::head_on(r, rho)
            .velocity(v * DVec3::X)
            .coeffs(PairCoeffs::hooke(1e4, 4e3, e))
            .law(hooke_law(damping))
            .dt(1e-6)
            .audit()
            .run_impact(100_000);
        let a = audit(&imp.sim);
        let d = a.dissipated[0];
        let e_seen = imp.v.length() / imp.v_before.length();
        let closed = 0.5 * m_eff * (2.0 * v).powi(2) * (1.0 - e_seen * e_seen);
        assert!(
            rel_err(d, closed) < 1e-3,
            "{damping:?} e {e}: {d} J vs {closed} J"
        );
        assert!(
            rel_err(d, imp.ke0 - imp.ke1) < 1e-3,
            "{d} vs {}",
            imp.ke0 - imp.ke1
        );
        if damping == Damping::Rd {
            let ideal = 0.5 * m_eff * (2.0 * v).powi(2) * (1.0 - e * e);
            assert!(rel_err(d, ideal) < 0.01, "RD e {e}: {d} J vs {ideal} J");
        }
        assert_eq!(a.dissipated[1..], [0.0; 3], "no friction, nothing else");
        assert!(
            closure(&imp.sim).abs() < 1e-4 * d,
            "closure {}",
            closure(&imp.sim)
        );
    }
}

/// An oblique Hertz-Mindlin impact on the floor (glass, e = 0.5, mu_s =
/// 0.3, NRD): the kinetic energy lost goes to the normal dashpot and to
/// sliding (within 1e-3 of it), with the Mindlin rescaling of the
/// tangential spring on the way in; both take part.
#[test]
fn hertz_oblique_impact_dissipation_is_the_energy_lost() {
    let c = hertz_rigid_wall(GLASS, 0.5, 0.3);
    let imp = ImpactBuilder::on_floor(0.005, GLASS.rho)
        .velocity(DVec3::new(0.6, 0.0, -1.0))
        .coeffs(c)
        .law(ContactLaw {
            normal: NormalModel::Hertz,
            ..hooke_law(Damping::Nrd)
        })
        .dt(1e-7)
        .audit()
        .run_impact(100_000);
    let a = audit(&imp.sim);
    let lost = imp.ke0 - imp.ke1;
    assert!(
        a.dissipated[0] > 0.1 * lost && a.dissipated[1] > 0.1 * lost,
        "{:?}",
        a.dissipated
    );
    assert!(
        rel_err(a.dissipated_total(), lost) < 1e-3,
        "{} J vs {lost} J",
        a.dissipated_total()
    );
    assert!(
        closure(&imp.sim).abs() < 1e-3 * lost,
        "closure {}",
        closure(&imp.sim)
    );
}

/// A sphere set sliding on the floor without spin slides until its contact
/// point sticks, after `d = v0^2 / (7 mu g)`, then rolls at `5/7 v0`
/// (rolling friction off): sliding dissipates `mu m g d = m v0^2 / 7`
/// (0.1 %: the tangential spring and the normal dashpot's share).
#[test]
fn sliding_dissipates_mu_m_g_d() {
    let (r, rho, v0, mu) = (0.005, 2500.0, 0.4, 0.3);
    let c = PairCoeffs::hooke(1e5, 4e4, 0.5).with_mu_s(mu);
    let mut sim = resting_on_floor(
        c,
        DVec3::new(0.0, 0.0, -G),
        r,
        rho,
        v0 * DVec3::X,
        DVec3::ZERO,
    )
    .law(hooke_law(Damping::Nrd))
    .dt(1e-6)
    .audit()
    .build();
    let t_stick = 2.0 * v0 / (7.0 * mu * G);
    for _ in 0..((1.5 * t_stick / 1e-6) as usize) {
        sim.step();
    }
    let m = sphere_mass(r, rho);
    let d = v0 * v0 / (7.0 * mu * G);
    let want = mu * m * G * d;
    let a = audit(&sim);
    assert!(
        rel_err(a.dissipated[1], want) < 1e-3,
        "{} J vs {want} J",
        a.dissipated[1]
    );
    let vx = sim.state.particles.v[0].x;
    assert!(rel_err(vx, 5.0 / 7.0 * v0) < 0.01, "rolls at {vx} m/s");
    assert!(
        closure(&sim).abs() < 1e-3 * want,
        "closure {}",
        closure(&sim)
    );
}

/// A sphere rolling on the floor is stopped by rolling resistance (EPSD,
/// eqs. 9-16): its kinetic energy `7/10 m v0^2` goes to rolling (within
/// 0.1 %, the rest to sliding and the dashpots), under RSR and SSR alike
/// (a static wall: no unbalanced work).
#[test]
fn rolling_resistance_dissipates_the_kinetic_energy() {
    let (r, rho, v0) = (0.005, 2500.0, 0.05);
    for bending in [Bending::Rsr, Bending::Ssr] {
        let c = PairCoeffs::hooke(1e5, 4e4, 0.5).friction(0.5, 0.3, 0.0, 0.3);
        let law = ContactLaw {
            normal: NormalModel::Hooke,
            damping: Damping::Nrd,
            rolling: Rolling::Epsd,
            bending,
            twisting: false,
        };
        let w0 = DVec3::new(0.0, v0 / r, 0.0);
        let mut sim = resting_on_floor(c, DVec3::new(0.0, 0.0, -G), r, rho, v0 * DVec3::X, w0)
            .law(law)
            .dt(1e-6)
            .audit()
            .build();
        let ke0 = ke(&sim.state.particles);
        for _ in 0..200_000 {
            sim.step();
        }
        let a = audit(&sim);
        assert!(ke(&sim.state.particles) < 1e-3 * ke0, "stopped");
        assert!(
            rel_err(a.dissipated[2], ke0) < 1e-3,
            "{bending:?}: {} J of {ke0} J",
            a.dissipated[2]
        );
        assert_eq!(a.work_unbalanced, 0.0);
        assert!(
            closure(&sim).abs() < 1e-3 * ke0,
            "closure {}",
            closure(&sim)
        );
    }
}

/// A sphere spinning about the floor's normal is stopped by twisting
/// friction (eqs. 17-22): `I w0^2 / 2` goes to twisting (0.1 %).
#[test]
fn twisting_dissipates_the_spin() {
    let (r, rho, w0) = (0.005, 2500.0, 20.0);
    let c = PairCoeffs::hooke(1e5, 4e4, 0.5).friction(0.5, 0.0, 0.3, 0.3);
    let law = ContactLaw {
        normal: NormalModel::Hooke,
        damping: Damping::Nrd,
        rolling: Rolling::None,
        bending: Bending::Ssr,
        twisting: true,
    };
    let mut sim = resting_on_floor(
        c,
        DVec3::new(0.0, 0.0, -G),
        r,
        rho,
        DVec3::ZERO,
        w0 * DVec3::Z,
    )
    .law(law)
    .dt(1e-6)
    .audit()
    .build();
    let spin = 0.5 * 0.4 * sphere_mass(r, rho) * r * r * w0 * w0;
    for _ in 0..100_000 {
        sim.step();
    }
    let a = audit(&sim);
    assert!(sim.state.particles.w[0].length() < 1e-3 * w0, "stopped");
    assert!(
        rel_err(a.dissipated[3], spin) < 1e-3,
        "{} J vs {spin} J",
        a.dissipated[3]
    );
    assert!(
        closure(&sim).abs() < 1e-3 * spin,
        "closure {}",
        closure(&sim)
    );
}

/// The drum scenario made small: 400 particles, settled for 0.4 s, then
/// turning at 60 rpm (ramped over 0.1 s) until `end`, the contact law
/// reading the velocity `velocity` (`run.velocity_at_force`).
fn small_drum(bending: &str, rolling: &str, velocity: &str, end: f64) -> Simulation {
    let sets: Vec<String> = [
        "particles.0.count=400".to_string(),
        "output.energy_audit=true".into(),
        format!("contact.bending={bending}"),
        format!("contact.rolling={rolling}"),
        "walls.drum.rotation.start=0.4".into(),
        "walls.drum.rotation.ramp=0.1".into(),
        format!("run.duration={end}"),
        format!("run.velocity_at_force={velocity}"),
    ]
    .into();
    let loaded = Loaded::from_text("drum", scenarios::DRUM, &sets).unwrap();
    loaded.prepare().unwrap().sim
}

/// Angular momentum of the bed about the drum axis (kg m^2/s) and the
/// torque of gravity on it (N m).
fn bed_about_axis(sim: &Simulation, c: DVec3, axis: DVec3) -> (f64, f64) {
    let p = &sim.state.particles;
    let (mut l, mut tg) = (0.0, 0.0);
    for k in 0..p.len() {
        let d = p.x[k] - c;
        l += (p.mass[k] * d.cross(p.v[k]) + p.inertia[k] * p.w[k]).dot(axis);
        tg += (d.cross(p.mass[k] * sim.params.gravity)).dot(axis);
    }
    (l, tg)
}

/// At 60 rpm the mean balanced drum torque about the axis equals gravity's
/// torque on the bed less the bed's `dL/dt` (3 %), for RSR, SSR and the
/// objective form: the wall loads are the reaction of what the bed
/// receives. What remains is made inside the bed: RSR's pair torques add
/// up (eq. 15), SSR's cancel only between equal radii (eq. 24), and the
/// branch vectors' full radius leaves `d n x F_t` (docs/model.md); RSR's
/// comes to about 1.4 % here. The model's torque departs from the
/// balanced one under RSR and SSR only.
#[test]
fn balanced_drum_torque_matches_the_bed_angular_momentum() {
    for bending in ["objective", "ssr", "rsr"] {
        let mut sim = small_drum(bending, "epsd", "half-step", 1.0);
        let rot = sim.state.walls.walls[0].spin().unwrap();
        let (c, axis) = (rot.point, rot.axis);
        let dt = sim.params.dt;
        let n0 = (0.6 / dt).round() as u64;
        sim.steps_while(n0, |_| true);
        let (l0, _) = bed_about_axis(&sim, c, axis);
        let (mut tw, mut tm, mut tg, mut k) = (0.0, 0.0, 0.0, 0);
        let steps = (0.4 / dt).round() as u64;
        sim.steps_while(steps, |s| {
            tw += s.last.wall_torque[0].dot(axis);
            tm += s.last.wall_torque_model[0].dot(axis);
            tg += bed_about_axis(s, c, axis).1;
            k += 1;
            true
        });
        let (l1, _) = bed_about_axis(&sim, c, axis);
        let (tw, tm, tg) = (tw / k as f64, tm / k as f64, tg / k as f64);
        let dl = (l1 - l0) / (steps as f64 * dt);
        let want = tg - dl;
        assert!(
            rel_err(tw, want) < 0.03,
            "{bending}: balanced {tw} N m vs {want} N m"
        );
        let departs = rel_err(tm, tw);
        if bending == "objective" {
            assert!(departs < 0.01, "objective balances: model {tm} vs {tw}");
        } else {
            assert!(departs > 0.2, "{bending}: model {tm} vs balanced {tw}");
        }
    }
}

/// Closure within 1e-3 of the energy turned over, over the small drum
/// (filling, settling and turning) with the objective form and with no
/// rolling friction, each at either velocity the law may read, and over a
/// ledge collapse.
#[test]
fn energy_closes_over_drum_and_ledge_runs() {
    let cases = [
        ("objective", "epsd", "half-step"),
        ("ssr", "none", "half-step"),
        ("objective", "epsd", "synchronized"),
        ("ssr", "none", "synchronized"),
    ];
    for (bending, rolling, velocity) in cases {
        let mut sim = small_drum(bending, rolling, velocity, 0.8);
        let n = (0.8 / sim.params.dt).round() as u64;
        sim.steps_while(n, |_| true);
        let (cl, to) = (closure(&sim), turnover(&sim));
        assert!(
            cl.abs() < 1e-3 * to,
            "{bending} {rolling} {velocity}: closure {cl} J of {to} J"
        );
        println!("{bending} {rolling} {velocity}: closure {cl:.3e} J of {to:.4e} J");
        assert!(audit(&sim).work_walls[0] > 0.1 * to, "the drive works");
    }
    for velocity in ["half-step", "synchronized"] {
        let sets: Vec<String> = [
            "particles.0.count=500".to_string(),
            "output.energy_audit=true".into(),
            "contact.bending=objective".into(),
            "run.duration=0.2".into(),
            "walls.ledge_left.remove_at=0.1".into(),
            "walls.ledge_right.remove_at=0.1".into(),
            format!("run.velocity_at_force={velocity}"),
        ]
        .into();
        let ledge = include_str!("../scenarios/ledge.toml");
        let mut sim = Loaded::from_text("ledge", ledge, &sets)
            .unwrap()
            .prepare()
            .unwrap()
            .sim;
        let n = (0.2 / sim.params.dt).round() as u64;
        sim.steps_while(n, |_| true);
        let (cl, to) = (closure(&sim), turnover(&sim));
        println!("ledge {velocity}: closure {cl:.3e} J of {to:.4e} J");
        assert!(
            to > 0.0 && cl.abs() < 1e-3 * to,
            "ledge {velocity}: closure {cl} J of {to} J"
        );
    }
}

/// The audit changes no bit of the trajectory, and its sums have the same
/// bits on one thread and on two split into many ranges.
#[test]
fn audit_leaves_the_trajectory_and_ignores_the_thread_count() {
    let run = |threads: usize, audit: bool| {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        pool.install(|| {
            let mut b = falling_box();
            if audit {
                b = b.audit();
            }
            let mut sim = b.build();
            sim.tuning.parallel_min_pairs = 0;
            sim.tuning.share_min = 64;
            sim.steps_while(3000, |_| true);
            sim
        })
    };
    let plain = run(1, false);
    let (one, two) = (run(1, true), run(2, true));
    assert_same_bits(&state_bits(&plain), &state_bits(&one), "audit on vs off");
    assert_same_bits(&state_bits(&one), &state_bits(&two), "1 vs 2 threads");
    let bits = |a: &EnergyAudit| {
        let mut v: Vec<u64> = a.dissipated.map(f64::to_bits).to_vec();
        v.extend(a.work_walls.iter().map(|w| w.to_bits()));
        v.extend([a.work_unbalanced, a.stored, a.start].map(f64::to_bits));
        v
    };
    assert_eq!(bits(audit(&one)), bits(audit(&two)));
    assert!(audit(&one).dissipated_total() > 0.0);
}

/// `scree run` with and without the audit: every row without it is the
/// start of the row with it, to the bit (the header too), and the audit's
/// columns follow.
#[test]
fn series_keeps_its_columns_with_the_audit() {
    let d = tmpdir("energy", "columns");
    let sc = write(&d, "box.toml", scenarios::BOX);
    let run = |audit: bool| {
        let out = d.join(format!("audit-{audit}"));
        scree_ok(&[
            "run",
            arg(&sc),
            "--out",
            arg(&out),
            "-q",
            "--set",
            &format!("output.energy_audit={audit}"),
        ]);
        std::fs::read_to_string(out.join("series.csv")).unwrap()
    };
    let (off, on) = (run(false), run(true));
    let (off, on): (Vec<&str>, Vec<&str>) = (off.lines().collect(), on.lines().collect());
    assert_eq!(off.len(), on.len());
    assert!(off.len() > 3);
    for (a, b) in off.iter().zip(&on) {
        assert!(b.starts_with(&format!("{a},")), "{a}\n{b}");
    }
    assert!(on[0].ends_with(
        "work_floor,work_unbalanced,energy_spring,energy_potential,energy_flow,energy_closure"
    ));
}
