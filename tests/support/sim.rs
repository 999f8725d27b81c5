//! A simulation builder with defaults and chained setters, contact laws and
//! friction coefficients, walls, sphere packs, and state bits.

use super::{DENSITY, G};
use glam::DVec3;
use rand::{RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use scree::contact::{Bending, ContactLaw, Damping, NormalModel, PairCoeffs, Rolling};
use scree::integrate::VelocityAtForce;
use scree::sim::{SimParams, Simulation};
use scree::state::Particles;
use scree::walls::{Plane, Shape, Wall, WallSet};

/// Builds a [`Simulation`]. Defaults: `dt = 1e-5` s, gravity `-G z`, skin
/// 1 mm, no re-ordering, the paper's law (`ContactLaw::default()`),
/// frictionless Hooke coefficients `k_n = 1e4`, `k_s = 4e3` N/m, `e = 0.5`
/// for pairs and walls, no particles, no walls.
#[derive(Clone, Debug)]
pub struct SimBuilder {
    params: SimParams,
    law: ContactLaw,
    pp: PairCoeffs,
    wp: PairCoeffs,
    particles: Particles,
    walls: WallSet,
}

impl Default for SimBuilder {
    fn default() -> Self {
        let c = PairCoeffs::hooke(1.0e4, 4.0e3, 0.5);
        SimBuilder {
            params: SimParams {
                dt: 1e-5,
                gravity: DVec3::new(0.0, 0.0, -G),
                skin: 1e-3,
                reorder_interval: 0,
                energy_audit: false,
                velocity_at_force: VelocityAtForce::HalfStep,
            },
            law: ContactLaw::default(),
            pp: c,
            wp: c,
            particles: Particles::default(),
            walls: WallSet::default(),
        }
    }
}

impl SimBuilder {
    pub fn new() -> Self {
        Self::default()
    }
    /// Time step (s).
    pub fn dt(mut self, dt: f64) -> Self {
        self.params.dt = dt;
        self
    }
    /// Gravitational acceleration (m/s^2).
    pub fn gravity(mut self, g: DVec3) -> Self {
        self.params.gravity = g;
        self
    }
    pub fn no_gravity(self) -> Self {
        self.gravity(DVec3::ZERO)
    }
    /// Verlet skin (m).
    pub fn skin(mut self, skin: f64) -> Self {
        self.params.skin = skin;
        self
    }
    /// Cell-order re-ordering every this many steps (0: never).
    pub fn reorder_interval(mut self, steps: u64) -> Self {
        self.params.reorder_interval = steps;
        self
    }
    /// The velocity the contact law reads.
    pub fn velocity_at_force(mut self, v: VelocityAtForce) -> Self {
        self.params.velocity_at_force = v;
        self
    }
    /// Keeps the energy audit ([`scree::energy`]).
    pub fn audit(mut self) -> Self {
        self.params.energy_audit = true;
        self
    }

    pub fn law(mut self, law: ContactLaw) -> Self {
        self.law = law;
        self
    }
    /// The same coefficients for particle pairs and wall contacts.
    pub fn coeffs(mut self, c: PairCoeffs) -> Self {
        (self.pp, self.wp) = (c, c);
        self
    }
    /// Particle-pair coefficients only.
    pub fn pp(mut self, c: PairCoeffs) -> Self {
        self.pp = c;
        self
    }
    /// Wall-contact coefficients only.
    pub fn wp(mut self, c: PairCoeffs) -> Self {
        self.wp = c;
        self
    }
    /// Replaces the particles.
    pub fn particles(mut self, p: Particles) -> Self {
        self.particles = p;
        self
    }
    /// Adds a sphere, its id the number of particles before it.
    pub fn sphere(mut self, x: DVec3, v: DVec3, w: DVec3, r: f64, rho: f64) -> Self {
        let id = self.particles.len() as u32;
        self.particles.push_sphere(id, x, v, w, r, rho);
        self
    }
    pub fn walls(mut self, w: WallSet) -> Self {
        self.walls = w;
        self
    }
    /// The floor `z = 0` ([`floor`]) as the only wall.
    pub fn floor(self) -> Self {
        self.walls(floor())
    }
    pub fn params(&self) -> SimParams {
        self.params
    }
    pub fn build(self) -> Simulation {
        Simulation::new(
            self.params,
            self.law,
            self.pp,
            self.wp,
            self.particles,
            self.walls,
        )
    }
}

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

/// The plain linear spring-dashpot law: Hooke, the given damping mode, no
/// rolling resistance, no twisting (the bending switch is then irrelevant).
pub fn hooke_law(damping: Damping) -> ContactLaw {
    law(
        NormalModel::Hooke,
        damping,
        Rolling::None,
        Bending::Ssr,
        false,
    )
}

/// Chained setters of the friction coefficients of a [`PairCoeffs`].
pub trait Friction: Sized {
    /// Sliding, rolling and twisting friction and the rolling/twisting
    /// damping ratio.
    fn friction(self, mu_s: f64, mu_r: f64, mu_t: f64, eta_r: f64) -> Self;
    fn with_mu_s(self, mu_s: f64) -> Self;
}

impl Friction for PairCoeffs {
    fn friction(mut self, mu_s: f64, mu_r: f64, mu_t: f64, eta_r: f64) -> Self {
        (self.mu_s, self.mu_r, self.mu_t, self.eta_r) = (mu_s, mu_r, mu_t, eta_r);
        self
    }
    fn with_mu_s(mut self, mu_s: f64) -> Self {
        self.mu_s = mu_s;
        self
    }
}

/// Hooke coefficients with `k_s = 0.8 k_n`, restitution `e` and friction.
pub fn hooke(kn: f64, e: f64, mu_s: f64, mu_r: f64, mu_t: f64, eta_r: f64) -> PairCoeffs {
    PairCoeffs::hooke(kn, 0.8 * kn, e).friction(mu_s, mu_r, mu_t, eta_r)
}

/// A static wall of the given shapes, never removed.
pub fn wall(name: &str, shapes: Vec<Shape>) -> Wall {
    Wall {
        name: name.into(),
        shapes,
        motion: Vec::new(),
        mesh: None,
        remove_at: None,
    }
}

/// A static wall made of one infinite plane.
pub fn plane_wall(name: &str, point: DVec3, normal: DVec3) -> Wall {
    wall(name, vec![Shape::Plane(Plane { point, normal })])
}

/// A single floor plane `z = 0`, normal `+z`.
pub fn floor() -> WallSet {
    WallSet::new(vec![plane_wall("floor", DVec3::ZERO, DVec3::Z)])
}

/// An open-topped (or closed, with `lid`) box `lo..hi` of five (six) static
/// planes with inward normals.
pub fn box_walls(lo: DVec3, hi: DVec3, lid: bool) -> WallSet {
    let mut w = vec![
        plane_wall("floor", lo, DVec3::Z),
        plane_wall("x-", lo, DVec3::X),
        plane_wall("x+", hi, -DVec3::X),
        plane_wall("y-", lo, DVec3::Y),
        plane_wall("y+", hi, -DVec3::Y),
    ];
    if lid {
        w.push(plane_wall("lid", hi, -DVec3::Z));
    }
    WallSet::new(w)
}

/// Spheres on a cubic lattice of pitch `pitch` (m) filling `lo..hi`, at most
/// `n`, radii uniform in `[rmin, rmax]`, centres jittered by up to
/// `(pitch - 2 rmax)/2` so none overlap, velocities uniform in a cube of half
/// side `vmax` (m/s), no spin, density [`DENSITY`]. Deterministic for a
/// given `seed`.
#[allow(clippy::too_many_arguments)]
pub fn lattice_pack(
    n: usize,
    lo: DVec3,
    hi: DVec3,
    pitch: f64,
    rmin: f64,
    rmax: f64,
    vmax: f64,
    seed: u64,
) -> Particles {
    assert!(pitch > 2.0 * rmax);
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut p = Particles::default();
    let dims = ((hi - lo) / pitch).floor();
    let (nx, ny, nz) = (dims.x as usize, dims.y as usize, dims.z as usize);
    let jit = 0.5 * (pitch - 2.0 * rmax);
    'fill: for k in 0..nz {
        for j in 0..ny {
            for i in 0..nx {
                if p.len() == n {
                    break 'fill;
                }
                let mut u = || rng.random_range(-1.0..1.0);
                let c = lo + pitch * DVec3::new(i as f64 + 0.5, j as f64 + 0.5, k as f64 + 0.5);
                let x = c + jit * DVec3::new(u(), u(), u());
                let v = vmax * DVec3::new(u(), u(), u());
                let r = rng.random_range(rmin..=rmax);
                p.push_sphere(p.len() as u32, x, v, DVec3::ZERO, r, DENSITY);
            }
        }
    }
    assert_eq!(p.len(), n, "lattice too small for {n} spheres");
    p
}

/// Bit patterns of position, velocity and angular velocity of every particle,
/// sorted by particle id (independent of storage order).
pub fn state_bits(sim: &Simulation) -> Vec<(u32, [u64; 9])> {
    let p = &sim.state.particles;
    let mut out: Vec<(u32, [u64; 9])> = (0..p.len())
        .map(|k| {
            let (x, v, w) = (p.x[k], p.v[k], p.w[k]);
            let b = [x, v, w].map(|a| a.to_array().map(f64::to_bits));
            (p.id[k], b.concat().try_into().unwrap())
        })
        .collect();
    out.sort_by_key(|e| e.0);
    out
}

/// First difference between two [`state_bits`] snapshots, described, or `None`.
pub fn first_mismatch(a: &[(u32, [u64; 9])], b: &[(u32, [u64; 9])]) -> Option<String> {
    if a.len() != b.len() {
        return Some(format!(
            "particle counts differ: {} vs {}",
            a.len(),
            b.len()
        ));
    }
    const NAMES: [&str; 9] = [
        "x.x", "x.y", "x.z", "v.x", "v.y", "v.z", "w.x", "w.y", "w.z",
    ];
    let count = a.iter().zip(b).filter(|(p, q)| p != q).count();
    for (p, q) in a.iter().zip(b) {
        if p.0 != q.0 {
            return Some(format!("ids differ: {} vs {}", p.0, q.0));
        }
        for ((name, pb), qb) in NAMES.iter().zip(&p.1).zip(&q.1) {
            if pb != qb {
                let (u, v) = (f64::from_bits(*pb), f64::from_bits(*qb));
                return Some(format!(
                    "{count} particles differ; first: id {} {name}: {u:e} vs {v:e} (diff {:e})",
                    p.0,
                    u - v
                ));
            }
        }
    }
    None
}

/// Panics with `what` and the first difference unless `a` and `b` hold the
/// same bits.
pub fn assert_same_bits(a: &[(u32, [u64; 9])], b: &[(u32, [u64; 9])], what: &str) {
    if let Some(msg) = first_mismatch(a, b) {
        panic!("{what}: {msg}");
    }
}

/// A builder with one sphere of radius `r`, density `rho` resting on the
/// floor `z = 0` at its Hooke static overlap `m g_n / k_n` under `gravity`
/// (`g_n = -gravity.z`, into the floor; `k_n` of `c`), with velocity `v`
/// and spin `w`; coefficients `c` for walls and pairs, skin `0.1 r`.
pub fn resting_on_floor(
    c: PairCoeffs,
    gravity: DVec3,
    r: f64,
    rho: f64,
    v: DVec3,
    w: DVec3,
) -> SimBuilder {
    let d0 = super::sphere_mass(r, rho) * (-gravity.z) / c.kn;
    SimBuilder::new()
        .gravity(gravity)
        .skin(0.1 * r)
        .coeffs(c)
        .sphere(DVec3::new(0.0, 0.0, r - d0), v, w, r, rho)
        .floor()
}

/// 600 spheres (4-6 mm) on a lattice in an open box 0.1 x 0.1 x 0.15 m,
/// thrown down at 0.5 m/s with some scatter, with friction, rolling and
/// twisting: the multi-threaded bit-identity cases. Skin 0.5 mm, cell
/// re-ordering every 50 steps.
pub fn falling_box() -> SimBuilder {
    let (lo, hi) = (DVec3::ZERO, DVec3::new(0.1, 0.1, 0.15));
    let mut p = lattice_pack(600, lo, hi, 0.0121, 0.004, 0.006, 0.3, 5);
    for v in &mut p.v {
        v.z -= 0.5;
    }
    SimBuilder::new()
        .skin(5e-4)
        .reorder_interval(50)
        .coeffs(PairCoeffs::hooke(1.0e4, 4.0e3, 0.3).friction(0.5, 0.1, 0.1, 0.5))
        .particles(p)
        .walls(box_walls(lo, hi, false))
}

/// A static mesh wall of the triangles `tris` (m), default options.
pub fn mesh_wall(name: &str, tris: &[[DVec3; 3]]) -> Wall {
    use scree::walls::MeshData;
    use scree::walls::trimesh::{MeshOptions, from_triangles};
    let m = from_triangles(tris, &MeshOptions::default()).expect("a valid test mesh");
    let data = MeshData::new(m, name.into());
    Wall {
        shapes: vec![data.shape()],
        mesh: Some(data),
        ..wall(name, Vec::new())
    }
}

/// The square `|x|, |y| <= half` at `z = 0` as an `n` by `n` grid whose
/// inner corners are moved by up to `jitter` cells in x and y (the
/// surface stays flat), each cell split along a diagonal chosen at
/// random; the corner nearest `keep` is put exactly at `keep` (a vertex
/// under a sphere). Deterministic for a given `seed`.
pub fn floor_triangles(
    half: f64,
    n: usize,
    jitter: f64,
    seed: u64,
    keep: Option<DVec3>,
) -> Vec<[DVec3; 3]> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let cell = 2.0 * half / n as f64;
    let mut at = vec![vec![DVec3::ZERO; n + 1]; n + 1];
    for (i, row) in at.iter_mut().enumerate() {
        for (j, p) in row.iter_mut().enumerate() {
            let mut x = -half + cell * i as f64;
            let mut y = -half + cell * j as f64;
            if i > 0 && i < n && j > 0 && j < n {
                x += jitter * cell * rng.random_range(-1.0..1.0);
                y += jitter * cell * rng.random_range(-1.0..1.0);
            }
            *p = DVec3::new(x, y, 0.0);
        }
    }
    if let Some(k) = keep {
        let i = ((k.x + half) / cell).round() as usize;
        let j = ((k.y + half) / cell).round() as usize;
        at[i][j] = DVec3::new(k.x, k.y, 0.0);
    }
    let mut out = Vec::new();
    for i in 0..n {
        for j in 0..n {
            let (a, b, c, d) = (at[i][j], at[i + 1][j], at[i + 1][j + 1], at[i][j + 1]);
            if rng.random_range(0..2) == 0 {
                out.extend([[a, b, c], [a, c, d]]);
            } else {
                out.extend([[a, b, d], [b, c, d]]);
            }
        }
    }
    out
}
