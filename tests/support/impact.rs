//! Impacts: an [`ImpactBuilder`] for one sphere onto the floor or two equal
//! spheres head-on, [`run_impact`] to separation with its [`Impact`]
//! record, and the Hertz closed forms and materials of Chung & Ooi (2011).

use super::{SimBuilder, ke};
use glam::DVec3;
use scree::contact::{ContactLaw, PairCoeffs};
use scree::sim::Simulation;

/// What an impact hits.
#[derive(Clone, Copy, Debug)]
enum Target {
    /// The floor `z = 0`, the sphere above it.
    Floor,
    /// A second sphere like the first, at `+h x`, the first at `-h x`.
    Twin,
}

/// One sphere falling onto the floor, or two equal spheres closing
/// head-on along x, with no gravity. The starting surface gap defaults to
/// three steps of the approach speed. Skin `0.05 r` unless set.
#[derive(Clone, Debug)]
pub struct ImpactBuilder {
    target: Target,
    r: f64,
    rho: f64,
    v: DVec3,
    w: (DVec3, DVec3),
    gap: Option<f64>,
    sim: SimBuilder,
}

impl ImpactBuilder {
    fn new(target: Target, r: f64, rho: f64) -> Self {
        ImpactBuilder {
            target,
            r,
            rho,
            v: DVec3::ZERO,
            w: (DVec3::ZERO, DVec3::ZERO),
            gap: None,
            sim: SimBuilder::new().no_gravity().skin(0.05 * r),
        }
    }
    /// A sphere of radius `r`, density `rho` above the floor `z = 0`.
    pub fn on_floor(r: f64, rho: f64) -> Self {
        Self::new(Target::Floor, r, rho)
    }
    /// Two spheres of radius `r`, density `rho` on the x axis, ids 0 (at -x)
    /// and 1 (at +x).
    pub fn head_on(r: f64, rho: f64) -> Self {
        Self::new(Target::Twin, r, rho)
    }
    /// Velocity of sphere 0 (towards the floor: `v.z < 0`; of a pair: along
    /// +x, sphere 1 moving at `-v`).
    pub fn velocity(mut self, v: DVec3) -> Self {
        self.v = v;
        self
    }
    /// Spin of sphere 0.
    pub fn spin(mut self, w: DVec3) -> Self {
        self.w.0 = w;
        self
    }
    /// Spins of spheres 0 and 1 of a pair.
    pub fn spins(mut self, w0: DVec3, w1: DVec3) -> Self {
        self.w = (w0, w1);
        self
    }
    /// Surface gap (m) at the start.
    pub fn gap(mut self, gap: f64) -> Self {
        self.gap = Some(gap);
        self
    }
    pub fn law(mut self, law: ContactLaw) -> Self {
        self.sim = self.sim.law(law);
        self
    }
    pub fn coeffs(mut self, c: PairCoeffs) -> Self {
        self.sim = self.sim.coeffs(c);
        self
    }
    pub fn dt(mut self, dt: f64) -> Self {
        self.sim = self.sim.dt(dt);
        self
    }
    pub fn skin(mut self, skin: f64) -> Self {
        self.sim = self.sim.skin(skin);
        self
    }
    /// Keeps the energy audit.
    pub fn audit(mut self) -> Self {
        self.sim = self.sim.audit();
        self
    }
    pub fn build(self) -> Simulation {
        let dt = self.sim.params().dt;
        let (r, rho, v, (w0, w1)) = (self.r, self.rho, self.v, self.w);
        match self.target {
            Target::Floor => {
                let gap = self.gap.unwrap_or(3.0 * (-v.z) * dt);
                self.sim
                    .sphere(DVec3::new(0.0, 0.0, r + gap), v, w0, r, rho)
                    .floor()
                    .build()
            }
            Target::Twin => {
                let gap = self.gap.unwrap_or(3.0 * (2.0 * v.x) * dt);
                let h = r + 0.5 * gap;
                self.sim
                    .sphere(-h * DVec3::X, v, w0, r, rho)
                    .sphere(h * DVec3::X, -v, w1, r, rho)
                    .build()
            }
        }
    }
    /// Builds and runs to separation ([`run_impact`]).
    pub fn run_impact(self, max_steps: usize) -> Impact {
        run_impact(self.build(), max_steps)
    }
}

/// Record of one impact.
#[derive(Clone, Debug)]
pub struct Impact {
    /// Velocity (of sphere 0; for a pair, of 0 relative to 1) before and
    /// after separation.
    pub v_before: DVec3,
    pub v: DVec3,
    /// Spin of sphere 0 after separation.
    pub w: DVec3,
    /// Spin of sphere 1 after separation (pairs only).
    pub w1: DVec3,
    /// Steps in contact.
    pub steps: usize,
    /// Contact duration (s), steps in contact times dt.
    pub t_c: f64,
    /// Largest overlap (m).
    pub d_max: f64,
    /// Largest contact force on sphere 0 (N).
    pub f_max: f64,
    /// Kinetic energy before and after (J), translational plus rotational.
    pub ke0: f64,
    pub ke1: f64,
    /// The simulation after separation.
    pub sim: Simulation,
}

/// Velocity of sphere 0, relative to sphere 1 if there is one (storage
/// order: the impacts do not re-order).
fn relative_velocity(sim: &Simulation) -> DVec3 {
    let p = &sim.state.particles;
    if p.len() > 1 { p.v[0] - p.v[1] } else { p.v[0] }
}

/// Steps `sim` until a contact has been made and broken, recording the
/// impact. Asserts that a contact happened and that it ended within
/// `max_steps`.
pub fn run_impact(mut sim: Simulation, max_steps: usize) -> Impact {
    let (ke0, v_before) = (ke(&sim.state.particles), relative_velocity(&sim));
    let (mut steps, mut d_max, mut f_max) = (0usize, 0.0f64, 0.0f64);
    for _ in 0..max_steps {
        sim.step();
        let p = &sim.state.particles;
        if sim.last.contacts > 0 {
            steps += 1;
            f_max = f_max.max(p.f[0].length());
            let r_min = p.radius.iter().cloned().fold(f64::INFINITY, f64::min);
            d_max = d_max.max(sim.last.max_overlap_ratio * r_min);
        } else if steps > 0 {
            break;
        }
    }
    assert!(steps > 0, "no contact happened");
    assert_eq!(
        sim.last.contacts, 0,
        "contact did not end within {max_steps} steps"
    );
    let p = &sim.state.particles;
    Impact {
        v_before,
        v: relative_velocity(&sim),
        w: p.w[0],
        w1: if p.len() > 1 { p.w[1] } else { DVec3::ZERO },
        steps,
        t_c: steps as f64 * sim.params.dt,
        d_max,
        f_max,
        ke0,
        ke1: ke(p),
        sim,
    }
}

/// An isotropic elastic material.
#[derive(Clone, Copy, Debug)]
pub struct Material {
    pub e: f64,
    pub nu: f64,
    pub rho: f64,
}

const fn material(e: f64, nu: f64, rho: f64) -> Material {
    Material { e, nu, rho }
}

pub const GLASS: Material = material(48e9, 0.20, 2800.0);
pub const LIMESTONE: Material = material(20e9, 0.25, 2500.0);
pub const AL_ALLOY: Material = material(70e9, 0.30, 2699.0);
pub const MG_ALLOY: Material = material(40e9, 0.35, 1800.0);
pub const AL_OXIDE: Material = material(380e9, 0.23, 4000.0);
pub const CAST_IRON: Material = material(100e9, 0.25, 7000.0);
pub const AL_ALLOY_033: Material = material(70e9, 0.33, 2700.0);
pub const STEEL: Material = material(208e9, 0.30, 7850.0);
pub const POLYETHYLENE: Material = material(1e9, 0.40, 1400.0);
pub const NYLON: Material = material(2.5e9, 0.40, 1000.0);
pub const COPPER: Material = material(120e9, 0.35, 8900.0);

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
