//! Every contact of the present state, found again from the positions and
//! the kept histories: particle pairs, plane-like walls and meshes. The
//! blow-up checks read it for the stored spring energy and for the
//! deepest contact, so that both see the same contacts as the force pass.

use super::Simulation;
use crate::contact::{History, PairTable};
use crate::neighbor::NO_SLOT;
use crate::walls::trimesh::{MeshHit, Scratch};
use glam::DVec3;

/// What a contact is between (storage indices).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Between {
    /// Particles `a` and `b`, `a` the lower global id.
    Pair(usize, usize),
    /// Particle `k` and wall `wall` (index into `WallSet::walls`).
    Wall(usize, u32),
}

/// One contact as the positions and histories give it now.
#[derive(Clone, Copy, Debug)]
pub struct ContactView<'a> {
    /// The two bodies in contact.
    pub between: Between,
    /// Overlap (m), > 0 (or NaN, for a pair of a blown-up state).
    pub overlap: f64,
    /// Approach speed along the normal (m/s), positive while closing.
    pub approach: f64,
    /// Effective mass `m*` (kg): the particle's own mass at a wall.
    pub m_eff: f64,
    /// Effective radius `R*` (m), also the rolling radius: the particle's
    /// radius at a wall.
    pub r_eff: f64,
    /// The smaller radius (m), against which overlaps are limited.
    pub radius: f64,
    /// The contact's coefficients.
    pub table: &'a PairTable,
    /// Its springs (default for a mesh contact beyond the kept slots).
    pub hist: History,
}

impl Simulation {
    /// Calls `f` for every contact of the present positions: each listed
    /// pair that overlaps, each wall candidate that touches its (active)
    /// surface and each contact of a particle with a mesh surface
    /// ([`crate::walls::trimesh::TriMesh::contacts`]), with the history
    /// the force pass keeps for it.
    pub fn for_each_contact<'s>(&'s self, mut f: impl FnMut(&ContactView<'s>)) {
        let p = &self.state.particles;
        for (pr, &slot) in self.state.nl.pairs.iter().zip(&self.state.nl.slot) {
            let (a, b) = (pr[0] as usize, pr[1] as usize);
            let d = p.x[b] - p.x[a];
            let dist = d.length();
            let overlap = p.radius[a] + p.radius[b] - dist;
            // a NaN overlap is kept: the blow-up checks name it
            if overlap <= 0.0 {
                continue;
            }
            let n = d / dist;
            let (ma, mb) = (p.mass[a], p.mass[b]);
            f(&ContactView {
                between: Between::Pair(a, b),
                overlap,
                approach: (p.v[a] - p.v[b]).dot(n),
                m_eff: ma * mb / (ma + mb),
                r_eff: p.radius[a] * p.radius[b] / (p.radius[a] + p.radius[b]),
                radius: p.radius[a].min(p.radius[b]),
                table: self.pp_table(p.material[a], p.material[b]),
                hist: if slot == NO_SLOT {
                    History::default()
                } else {
                    self.state.nl.contacts.pairs.hist[slot as usize]
                },
            });
        }
        let wall_view = |k: usize, wall: u32, n: DVec3, p_hit: DVec3, overlap, hist| {
            let motion = &self.state.walls.motion[wall as usize];
            let (c, v) = motion.lever_origin(p_hit);
            let v_wall = v + motion.omega.cross(p_hit - c);
            ContactView {
                between: Between::Wall(k, wall),
                overlap,
                approach: (p.v[k] - v_wall).dot(n),
                m_eff: p.mass[k],
                r_eff: p.radius[k],
                radius: p.radius[k],
                table: self.wp_table(p.material[k], wall),
                hist,
            }
        };
        for (c, h) in self
            .state
            .nl
            .walls
            .iter()
            .zip(&self.state.nl.contacts.walls)
        {
            let k = c.particle as usize;
            let s = &self.state.walls.analytic[c.surface as usize];
            if let Some(hit) = s.shape.hit(p.x[k], p.radius[k], 0.0).filter(|_| s.active) {
                f(&wall_view(k, s.wall, hit.n, hit.p, hit.overlap, *h));
            }
        }
        let (mut scratch, mut hits) = (Scratch::default(), Vec::<MeshHit>::new());
        for (c, kept) in self
            .state
            .nl
            .meshes
            .iter()
            .zip(&self.state.nl.contacts.meshes)
        {
            let k = c.particle as usize;
            let s = &self.state.walls.meshes[c.surface as usize];
            if !s.active {
                continue;
            }
            let m = &s.shape;
            let tris =
                &self.state.nl.mesh_tris[c.tri_start as usize..(c.tri_start + c.tri_len) as usize];
            m.mesh.contacts(
                tris,
                m.to_mesh(p.x[k]),
                p.radius[k],
                &mut scratch,
                &mut hits,
            );
            // the force pass left each contact's normal in its slot
            // (crate::neighbor::mesh): the nearest started one is its own
            let mut taken = 0u8;
            for h in &hits {
                let best = (kept.0.iter().enumerate())
                    .filter(|(j, sl)| sl.hist.started && taken & (1 << j) == 0)
                    .map(|(j, sl)| (sl.n.dot(h.n), j))
                    .filter(|(cos, _)| *cos > 0.5)
                    .max_by(|x, y| x.0.total_cmp(&y.0));
                let hist = best.map_or(History::default(), |(_, j)| {
                    taken |= 1 << j;
                    kept.0[j].hist
                });
                f(&wall_view(
                    k,
                    s.wall,
                    m.q * h.n,
                    m.to_world(h.p),
                    h.overlap,
                    hist,
                ));
            }
        }
    }

    /// Elastic energy (J) held by the springs of every contact now: what
    /// the energy audit counts as stored ([`crate::contact::ContactLaw::stored_energy`]), the
    /// normal spring of either law, the tangential spring (Hertz-Mindlin's
    /// at its present stiffness) and the rolling and twisting springs,
    /// for particle pairs, walls and meshes alike.
    pub fn spring_energy(&self) -> f64 {
        let mut e = 0.0;
        self.for_each_contact(|c| {
            e += (self.law)
                .stored_energy(&c.table.k, &c.hist, c.r_eff, c.overlap)
                .total();
        });
        e
    }

    fn pp_table(&self, a: u16, b: u16) -> &PairTable {
        self.tables.pp_at(self.tables.pp_index(a, b)).0
    }

    fn wp_table(&self, m: u16, wall: u32) -> &PairTable {
        self.tables.wp_at(self.tables.wp_index(m, wall)).0
    }
}
