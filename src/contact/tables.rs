//! The pair tables of a scenario's materials, derived once at set-up: one
//! [`PairTable`] per particle-particle material pair (`M x M`) and per
//! particle material and wall kind (`M x W`), and each table's coefficients
//! splatted over the lanes of a batch.
//!
//! The particle material of a particle is its [`crate::state::Particles`]
//! `material`; a wall's kind is its column ([`Tables::new`]), by default
//! column 0. With one material and one wall kind ([`Tables::single`]) the
//! force pass reads one table for everything without looking at materials.
//! The lanes are crate-private (their arithmetic may be AVX); a library user reads
//! the tables ([`Tables::pp_table`], [`Tables::pp`]).

use super::lanes::L;
use super::{Coeffs, PairCoeffs, PairTable};

/// The pair tables of `M` particle materials and `W` wall kinds.
#[derive(Clone, Debug, PartialEq)]
pub struct Tables {
    materials: usize,
    wall_kinds: usize,
    /// Particle pairs, `a * M + b` (symmetric).
    pp: Vec<PairTable>,
    /// Wall contacts, `m * W + column`.
    wp: Vec<PairTable>,
    /// The same, splatted over the lanes of a batch.
    pp_lanes: Vec<Coeffs<L>>,
    wp_lanes: Vec<Coeffs<L>>,
    /// Each wall's column (by its index in [`crate::walls::WallSet`]).
    wall_column: Vec<u16>,
}

impl Tables {
    /// One particle material and one wall kind: `pp` for every particle
    /// pair, `wp` for every wall contact.
    pub fn single(pp: &PairCoeffs, wp: &PairCoeffs) -> Self {
        Self::new(1, 1, vec![*pp], vec![*wp], Vec::new())
    }

    /// `materials` particle materials and `wall_kinds` wall kinds: `pp[a *
    /// materials + b]` for a particle pair of materials `a`, `b` (the table
    /// must be symmetric), `wp[m * wall_kinds + c]` for a particle of
    /// material `m` on a wall of column `c`; `wall_column[w]` is wall `w`'s
    /// column (a wall past its end has column 0). The rolling and twisting
    /// stiffness must be given in every table or in none (a batch's lanes
    /// share the law's form).
    pub fn new(
        materials: usize,
        wall_kinds: usize,
        pp: Vec<PairCoeffs>,
        wp: Vec<PairCoeffs>,
        wall_column: Vec<u16>,
    ) -> Self {
        assert!(materials >= 1 && wall_kinds >= 1);
        assert!(materials <= u16::MAX as usize + 1, "too many materials");
        assert_eq!(pp.len(), materials * materials, "particle pair tables");
        assert_eq!(wp.len(), materials * wall_kinds, "wall tables");
        assert!(wall_column.iter().all(|&c| (c as usize) < wall_kinds));
        // NaN-tolerant: a scenario with a problem builds its tables before
        // it is refused
        let same = |x: &PairCoeffs, y: &PairCoeffs| x == y || format!("{x:?}") == format!("{y:?}");
        for a in 0..materials {
            for b in 0..a {
                assert!(
                    same(&pp[a * materials + b], &pp[b * materials + a]),
                    "particle pair tables must be symmetric"
                );
            }
        }
        let form = |c: &PairCoeffs| (c.kr.is_some(), c.kt.is_some());
        assert!(
            pp.iter().chain(&wp).all(|c| form(c) == form(&pp[0])),
            "k_r and k_t are given in every table or in none"
        );
        let pp: Vec<PairTable> = pp.iter().map(PairTable::new).collect();
        let wp: Vec<PairTable> = wp.iter().map(PairTable::new).collect();
        Tables {
            materials,
            wall_kinds,
            pp_lanes: pp.iter().map(|t| Coeffs::splat(&t.k)).collect(),
            wp_lanes: wp.iter().map(|t| Coeffs::splat(&t.k)).collect(),
            pp,
            wp,
            wall_column,
        }
    }

    /// Particle materials `M`.
    pub fn materials(&self) -> usize {
        self.materials
    }

    /// Wall kinds `W`.
    pub fn wall_kinds(&self) -> usize {
        self.wall_kinds
    }

    /// Every particle pair reads one table (`M = 1`).
    pub fn single_pp(&self) -> bool {
        self.materials == 1
    }

    /// Every wall contact reads one table (`M = 1` and every wall of one
    /// column).
    pub fn single_wp(&self) -> bool {
        self.materials == 1 && self.wall_column.windows(2).all(|w| w[0] == w[1])
    }

    /// The index of the particle pair table of materials `a`, `b`.
    #[inline(always)]
    pub fn pp_index(&self, a: u16, b: u16) -> usize {
        a as usize * self.materials + b as usize
    }

    /// The index of the table of a particle of material `m` on wall `wall`.
    #[inline(always)]
    pub fn wp_index(&self, m: u16, wall: u32) -> usize {
        let c = self
            .wall_column
            .get(wall as usize)
            .map_or(0, |&c| c as usize);
        m as usize * self.wall_kinds + c
    }

    /// Particle pair table `i` ([`Self::pp_index`]).
    #[inline(always)]
    pub fn pp_table(&self, i: usize) -> &PairTable {
        &self.pp[i]
    }

    /// Wall table `i` ([`Self::wp_index`]).
    #[inline(always)]
    pub fn wp_table(&self, i: usize) -> &PairTable {
        &self.wp[i]
    }

    /// Particle pair table `i` ([`Self::pp_index`]) and its lanes
    /// (crate-private: the lanes' arithmetic may be AVX,
    /// [`crate::contact::lanes`]).
    #[inline(always)]
    pub(crate) fn pp_at(&self, i: usize) -> (&PairTable, &Coeffs<L>) {
        (&self.pp[i], &self.pp_lanes[i])
    }

    /// Wall table `i` ([`Self::wp_index`]) and its lanes (crate-private, as
    /// [`Self::pp_at`]).
    #[inline(always)]
    pub(crate) fn wp_at(&self, i: usize) -> (&PairTable, &Coeffs<L>) {
        (&self.wp[i], &self.wp_lanes[i])
    }

    /// The coefficients of a particle pair of materials `a`, `b`.
    pub fn pp(&self, a: u16, b: u16) -> &PairCoeffs {
        &self.pp[self.pp_index(a, b)].c
    }

    /// The coefficients of a particle of material `m` on wall `wall`.
    pub fn wp(&self, m: u16, wall: u32) -> &PairCoeffs {
        &self.wp[self.wp_index(m, wall)].c
    }

    /// Every particle pair table (`M x M`, row by row).
    pub fn all_pp(&self) -> impl Iterator<Item = &PairCoeffs> {
        self.pp.iter().map(|t| &t.c)
    }

    /// Every wall table (`M x W`, row by row).
    pub fn all_wp(&self) -> impl Iterator<Item = &PairCoeffs> {
        self.wp.iter().map(|t| &t.c)
    }
}
