//! Shared helpers of the contact-law verification tests (rolling, twisting,
//! bending kinematics, Chung & Ooi 2011). Kept apart from `tests/common/`.
#![allow(dead_code)]

use glam::DVec3;
use scree::contact::{Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use scree::sim::{SimParams, Simulation};
use scree::state::Particles;
use scree::walls::{Plane, Shape, Wall, WallSet};

pub const G: f64 = 9.81;

/// A contact law from its five switches.
pub fn law(
    normal: NormalModel,
    damping: Damping,
    rolling: Rolling,
    bending: Bending,
    twisting: bool,
) -> ContactLaw {
    ContactLaw {
        normal,
        damping,
        rolling,
        bending,
        twisting,
    }
}

/// A static horizontal floor `z = 0`, normal `+z`.
pub fn floor() -> WallSet {
    WallSet::new(vec![Wall {
        name: "floor".into(),
        shapes: vec![Shape::Plane(Plane {
            point: DVec3::ZERO,
            normal: DVec3::Z,
        })],
        rotation: None,
        remove_at: None,
    }])
}

/// Mass (kg) of a solid sphere.
pub fn sphere_mass(radius: f64, density: f64) -> f64 {
    density * 4.0 / 3.0 * std::f64::consts::PI * radius.powi(3)
}

/// One sphere resting on the floor `z = 0` at its static overlap under
/// gravity `g` (components: `g_n` into the floor), with velocity `v` and spin `w`.
#[allow(clippy::too_many_arguments)]
pub fn sphere_on_floor(
    law: ContactLaw,
    wp: PairCoeffs,
    radius: f64,
    density: f64,
    v: DVec3,
    w: DVec3,
    gravity: DVec3,
    dt: f64,
) -> Simulation {
    let m = sphere_mass(radius, density);
    // Hooke static overlap m g_n / k_n
    let d0 = m * (-gravity.z) / wp.kn;
    let mut p = Particles::default();
    p.push_sphere(0, DVec3::new(0.0, 0.0, radius - d0), v, w, radius, density);
    Simulation::new(
        SimParams {
            dt,
            gravity,
            skin: 0.1 * radius,
            reorder_interval: 0,
        },
        law,
        wp,
        wp,
        p,
        floor(),
    )
}

/// A Hooke floor contact with friction: `k_n`, `k_s = 0.8 k_n`, `e` for the
/// normal damping, `mu_s`, `mu_r`, `mu_t`, `eta_r`.
pub fn hooke(kn: f64, e: f64, mu_s: f64, mu_r: f64, mu_t: f64, eta_r: f64) -> PairCoeffs {
    let mut c = PairCoeffs::hooke(kn, 0.8 * kn, e);
    c.mu_s = mu_s;
    c.mu_r = mu_r;
    c.mu_t = mu_t;
    c.eta_r = eta_r;
    c
}

/// An isotropic elastic material.
#[derive(Clone, Copy, Debug)]
pub struct Material {
    pub e: f64,
    pub nu: f64,
    pub rho: f64,
}

pub const GLASS: Material = Material {
    e: 48e9,
    nu: 0.20,
    rho: 2800.0,
};
pub const LIMESTONE: Material = Material {
    e: 20e9,
    nu: 0.25,
    rho: 2500.0,
};
pub const AL_ALLOY: Material = Material {
    e: 70e9,
    nu: 0.30,
    rho: 2699.0,
};
pub const MG_ALLOY: Material = Material {
    e: 40e9,
    nu: 0.35,
    rho: 1800.0,
};
pub const AL_OXIDE: Material = Material {
    e: 380e9,
    nu: 0.23,
    rho: 4000.0,
};
pub const CAST_IRON: Material = Material {
    e: 100e9,
    nu: 0.25,
    rho: 7000.0,
};
pub const AL_ALLOY_033: Material = Material {
    e: 70e9,
    nu: 0.33,
    rho: 2700.0,
};
pub const STEEL: Material = Material {
    e: 208e9,
    nu: 0.30,
    rho: 7850.0,
};
pub const POLYETHYLENE: Material = Material {
    e: 1e9,
    nu: 0.40,
    rho: 1400.0,
};
pub const NYLON: Material = Material {
    e: 2.5e9,
    nu: 0.40,
    rho: 1000.0,
};
pub const COPPER: Material = Material {
    e: 120e9,
    nu: 0.35,
    rho: 8900.0,
};

/// Hertz-Mindlin coefficients of a pair of spheres of one material.
pub fn hertz_pp(m: Material, e: f64, mu_s: f64) -> PairCoeffs {
    let mut c = PairCoeffs::hertz(
        scree::contact::effective_youngs(m.e, m.nu, m.e, m.nu),
        scree::contact::effective_shear(m.e, m.nu, m.e, m.nu),
        e,
    );
    c.mu_s = mu_s;
    c
}

/// Hertz-Mindlin coefficients of a sphere on a rigid plane: the sphere's own
/// `E* = E/(1-nu^2)`, `G* = E/(2(2-nu)(1+nu))` (the plane's terms vanish).
pub fn hertz_rigid_wall(m: Material, e: f64, mu_s: f64) -> PairCoeffs {
    let mut c = PairCoeffs::hertz(
        m.e / (1.0 - m.nu * m.nu),
        m.e / (2.0 * (2.0 - m.nu) * (1.0 + m.nu)),
        e,
    );
    c.mu_s = mu_s;
    c
}

/// Analytic Hertz impact (no damping) for effective mass `m*`, radius `R*`,
/// modulus `E*`, impact speed `v`: `(d_max, F_max, t_c)` with
/// `d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5)`, `F = 4/3 E* sqrt(R*) d^(3/2)`,
/// `t_c = 2.868 (m*^2 / (R* E*^2 v))^(1/5)`.
pub fn hertz_impact(m_eff: f64, r_eff: f64, e_star: f64, v: f64) -> (f64, f64, f64) {
    let d = (15.0 * m_eff * v * v / (16.0 * e_star * r_eff.sqrt())).powf(0.4);
    let f = 4.0 / 3.0 * e_star * r_eff.sqrt() * d.powf(1.5);
    let t = 2.868 * (m_eff * m_eff / (r_eff * e_star * e_star * v)).powf(0.2);
    (d, f, t)
}

/// Result of one impact.
#[derive(Clone, Copy, Debug, Default)]
pub struct Impact {
    /// Velocity (of sphere 0; for a pair, of 0 relative to 1) after separation.
    pub v: DVec3,
    /// Spin of sphere 0 after separation.
    pub w: DVec3,
    /// Spin of sphere 1 after separation (pairs only).
    pub w1: DVec3,
    /// Contact duration (s), steps in contact times dt.
    pub t_c: f64,
    /// Largest overlap (m).
    pub d_max: f64,
    /// Largest contact force on sphere 0 (N).
    pub f_max: f64,
    /// Kinetic energy before and after (J), translational plus rotational.
    pub ke0: f64,
    pub ke1: f64,
}

/// Runs a simulation with no gravity until the contact has been made and
/// broken (or `max_steps`), recording the impact.
pub fn run_impact(mut sim: Simulation, max_steps: usize) -> Impact {
    let mut out = Impact {
        ke0: ke(&sim.particles),
        ..Default::default()
    };
    let mut touched = false;
    let mut steps_in = 0usize;
    for _ in 0..max_steps {
        sim.step();
        let p = &sim.particles;
        if sim.contacts > 0 {
            touched = true;
            steps_in += 1;
            out.f_max = out.f_max.max(p.f[0].length());
            out.d_max = out.d_max.max(
                sim.max_overlap_ratio * p.radius.iter().cloned().fold(f64::INFINITY, f64::min),
            );
        } else if touched {
            break;
        }
    }
    assert!(touched, "no contact happened");
    assert_eq!(
        sim.contacts, 0,
        "contact did not end within {max_steps} steps"
    );
    let p = &sim.particles;
    out.t_c = steps_in as f64 * sim.params.dt;
    out.v = if p.len() > 1 { p.v[0] - p.v[1] } else { p.v[0] };
    out.w = p.w[0];
    out.w1 = if p.len() > 1 { p.w[1] } else { DVec3::ZERO };
    out.ke1 = ke(p);
    out
}

/// Total kinetic energy (J).
pub fn ke(p: &Particles) -> f64 {
    p.kinetic_translational() + p.kinetic_rotational()
}

/// A sphere of material `m`, radius `r`, approaching the floor `z = 0` with
/// velocity `v` (v.z < 0) and spin `w`, starting a few steps away; no gravity.
pub fn wall_impact(
    law: ContactLaw,
    wp: PairCoeffs,
    m: Material,
    r: f64,
    v: DVec3,
    w: DVec3,
    dt: f64,
) -> Simulation {
    let mut p = Particles::default();
    let gap = 3.0 * (-v.z) * dt;
    p.push_sphere(0, DVec3::new(0.0, 0.0, r + gap), v, w, r, m.rho);
    Simulation::new(
        SimParams {
            dt,
            gravity: DVec3::ZERO,
            skin: 0.05 * r,
            reorder_interval: 0,
        },
        law,
        wp,
        wp,
        p,
        WallSet::new(vec![Wall {
            name: "floor".into(),
            shapes: vec![Shape::Plane(Plane {
                point: DVec3::ZERO,
                normal: DVec3::Z,
            })],
            rotation: None,
            remove_at: None,
        }]),
    )
}

/// Relative error `|a - b| / |b|`.
pub fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}
