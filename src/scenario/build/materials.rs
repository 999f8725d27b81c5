//! The validator of `[[materials]]` and `[[contact.pairs]]`, and the pair
//! tables that follow from them (docs/model.md, "Materials").
//!
//! A contact between materials A and B takes the `[[contact.pairs]]` entry
//! of A and B if there is one; otherwise, if entries of A with A and of B
//! with B are both given, their geometric means (restitution and each
//! friction coefficient, as LAMMPS `pair_style granular` mixes its damping
//! and friction coefficients); otherwise `[contact.pp]` (particle pairs) or
//! `[contact.wp]` (wall contacts). Hertz: `E*`, `G*` of each pair from the
//! two materials' Young's modulus and Poisson ratio.

use super::check::{Check, item, join, p};
use crate::contact::{self, NormalModel, PairCoeffs, Tables, damping};
use crate::scenario::load::{Seg, did_you_mean};
use crate::scenario::schema::{self, MaterialSpec};

/// Most `[[materials]]` a scenario may have: `M x (2M + 1)` pair tables.
pub const MAX_MATERIALS: usize = 256;

/// A material as the scenario names it, for the code that places particles
/// of it ([`super::Setup::material_index`]).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct MaterialInfo {
    /// The material's `name`.
    pub name: String,
    /// Density (kg/m^3); `None` for a material only walls use.
    pub density: Option<f64>,
}

/// Where a pair's coefficients come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Source {
    /// Its `[[contact.pairs]]` entry.
    Given,
    /// Mixed from the entries of each material with itself.
    Mixed,
    /// `[contact.pp]` or `[contact.wp]`.
    Default,
}

impl Source {
    /// The name `scree check` prints: `given`, `mixed` or `default`.
    pub fn name(self) -> &'static str {
        match self {
            Source::Given => "given",
            Source::Mixed => "mixed",
            Source::Default => "default",
        }
    }
}

/// One row of the pair table that `scree check` prints.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct PairRow {
    /// The particle material and the other body: a material's name, or
    /// `wall` for walls without a material.
    pub a: String,
    /// The other body.
    pub b: String,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// Sliding friction coefficient mu_s.
    pub mu_s: f64,
    /// Where the coefficients come from.
    pub source: Source,
}

/// What the materials give the set-up.
#[derive(Clone, Debug)]
pub(super) struct MaterialValues {
    pub infos: Vec<MaterialInfo>,
    /// Per material, its Young's modulus (Pa) and Poisson ratio (Hertz).
    moduli: Vec<(f64, f64)>,
}

/// `[[materials]]`: unique names of letters, digits, `_`, `-`; positive
/// density and modulus, Poisson ratio in (-1, 0.5).
pub(super) fn materials(
    c: &mut Check,
    specs: &[MaterialSpec],
    k: &schema::Contact,
) -> MaterialValues {
    let mut infos = Vec::new();
    let mut moduli = Vec::new();
    if specs.len() > MAX_MATERIALS {
        c.bad(
            p(&["materials"]),
            format!(
                "{} materials; at most {MAX_MATERIALS} (the pair tables grow as the square)",
                specs.len()
            ),
        );
    }
    for (i, m) in specs.iter().enumerate() {
        let base = item("materials", i);
        c.name(join(&base, &["name"]), &m.name);
        if specs[..i].iter().any(|o| o.name == m.name) {
            c.bad(
                join(&base, &["name"]),
                format!(
                    "value \"{}\" is used by an earlier material; names must be unique",
                    m.name
                ),
            );
        }
        let density = m
            .density
            .map(|v| c.positive(join(&base, &["density"]), v, " kg/m^3"));
        let e = m
            .youngs_modulus
            .map(|v| c.positive(join(&base, &["youngs_modulus"]), v, " Pa"));
        let nu = m.poisson_ratio;
        if let Some(v) = nu
            && !(v > -1.0 && v < 0.5)
        {
            c.bad(
                join(&base, &["poisson_ratio"]),
                format!("value {v} is out of range; allowed: (-1, 0.5)"),
            );
        }
        infos.push(MaterialInfo {
            name: m.name.clone(),
            density,
        });
        // a missing default is reported by `[contact]` under Hertz
        moduli.push((
            e.or(k.youngs_modulus).unwrap_or(f64::NAN),
            nu.or(k.poisson_ratio).unwrap_or(f64::NAN),
        ));
    }
    MaterialValues { infos, moduli }
}

impl MaterialValues {
    /// The names, for messages.
    fn names(&self) -> Vec<&str> {
        self.infos.iter().map(|m| m.name.as_str()).collect()
    }

    /// The index of the material `name` at the key `path`, or a problem
    /// naming the key, the value, the allowed names and the closest one.
    pub(super) fn lookup(&self, c: &mut Check, path: Vec<Seg>, name: &str) -> Option<u16> {
        if let Some(i) = self.infos.iter().position(|m| m.name == name) {
            return Some(i as u16);
        }
        let names = self.names();
        if names.is_empty() {
            c.bad(
                path,
                format!("value \"{name}\" is not a material: the scenario has no [[materials]]"),
            );
        } else {
            let allowed: Vec<String> = names.iter().map(|n| format!("\"{n}\"")).collect();
            c.bad(
                path,
                format!(
                    "value \"{name}\" is not a material; allowed: {}{}",
                    allowed.join(", "),
                    did_you_mean(name, &names)
                ),
            );
        }
        None
    }
}

/// A `[[contact.pairs]]` entry checked: its two materials and coefficients.
struct Entry {
    a: u16,
    b: u16,
    e: f64,
    mu: [f64; 4],
}

/// The pair tables: `M x M` particle pairs and `M x W` wall contacts, with
/// `W = M + 1` columns (0: a wall without material, `1 + m`: a wall of
/// material `m`); with no `[[materials]]`, the one implicit material and
/// [`Tables::single`]. `pp`, `wp` are `[contact.pp]`, `[contact.wp]` with
/// the global coefficients set (stiffness, rolling and twisting springs).
/// Also the rows that `scree check` prints.
#[allow(clippy::too_many_arguments)]
pub(super) fn tables(
    c: &mut Check,
    k: &schema::Contact,
    normal: Option<NormalModel>,
    (pp, wp): (&PairCoeffs, &PairCoeffs),
    mats: &MaterialValues,
    walls: &[schema::WallSpec],
) -> (Tables, Vec<PairRow>) {
    let entries = entries(c, &k.pairs, mats);
    let m = mats.infos.len();
    let mut columns = Vec::with_capacity(walls.len());
    for (i, w) in walls.iter().enumerate() {
        let col = match &w.material {
            Some(name) => mats
                .lookup(c, join(&item("walls", i), &["material"]), name)
                .map_or(0, |k| k + 1),
            None => 0,
        };
        columns.push(col);
    }
    if m == 0 || m > MAX_MATERIALS {
        let rows = vec![
            row("-", "-", &k.pp, Source::Default),
            row("-", "wall", &k.wp, Source::Default),
        ];
        return (Tables::single(pp, wp), rows);
    }
    let hertz = normal == Some(NormalModel::Hertz);
    let wall_moduli = (
        k.wall_youngs_modulus
            .or(k.youngs_modulus)
            .unwrap_or(f64::NAN),
        k.wall_poisson_ratio.or(k.poisson_ratio).unwrap_or(f64::NAN),
    );
    let name = |i: usize| mats.infos[i].name.as_str();
    // the rows `scree check` prints: of materials particles can be of
    let particles = |i: usize| mats.infos[i].density.is_some();
    let mut rows = Vec::new();
    let mut tp = vec![*pp; m * m];
    for a in 0..m {
        for b in a..m {
            let (mut t, source, e, mu_s) = resolve(&entries, a as u16, b as u16, pp, &k.pp);
            if hertz {
                set_moduli(&mut t, mats.moduli[a], mats.moduli[b]);
            }
            if particles(a) && particles(b) {
                rows.push(PairRow {
                    a: name(a).into(),
                    b: name(b).into(),
                    restitution: e,
                    mu_s,
                    source,
                });
            }
            // symmetric by construction (the table of b with a is a's with b)
            (tp[a * m + b], tp[b * m + a]) = (t, t);
        }
    }
    let w = m + 1;
    let mut tw = Vec::with_capacity(m * w);
    for a in 0..m {
        let mut t = *wp;
        if hertz {
            set_moduli(&mut t, mats.moduli[a], wall_moduli);
        }
        tw.push(t);
        if columns.contains(&0) && particles(a) {
            rows.push(row(name(a), "wall", &k.wp, Source::Default));
        }
        for b in 0..m {
            let (mut t, source, e, mu_s) = resolve(&entries, a as u16, b as u16, wp, &k.wp);
            if hertz {
                set_moduli(&mut t, mats.moduli[a], mats.moduli[b]);
            }
            if columns.contains(&(b as u16 + 1)) && particles(a) {
                rows.push(PairRow {
                    a: name(a).into(),
                    b: format!("wall of {}", name(b)),
                    restitution: e,
                    mu_s,
                    source,
                });
            }
            tw.push(t);
        }
    }
    (Tables::new(m, w, tp, tw, columns), rows)
}

fn row(a: &str, b: &str, k: &schema::PairKind, source: Source) -> PairRow {
    PairRow {
        a: a.into(),
        b: b.into(),
        restitution: k.restitution,
        mu_s: k.mu_s,
        source,
    }
}

/// The coefficients of materials `a`, `b` from `base` (the default, whose
/// keys `given` are): the entry of the pair, or the mix of the entries of
/// each with itself, or the default; with where they came from and the
/// restitution and `mu_s` taken.
fn resolve(
    entries: &[Entry],
    a: u16,
    b: u16,
    base: &PairCoeffs,
    given: &schema::PairKind,
) -> (PairCoeffs, Source, f64, f64) {
    let find = |x: u16, y: u16| {
        entries
            .iter()
            .find(|e| (e.a, e.b) == (x, y) || (e.a, e.b) == (y, x))
    };
    let (e, mu, source) = if let Some(p) = find(a, b) {
        (p.e, p.mu, Source::Given)
    } else if let (Some(pa), Some(pb)) = (find(a, a), find(b, b)) {
        let mix = |x: f64, y: f64| (x * y).sqrt();
        let mu = std::array::from_fn(|i| mix(pa.mu[i], pb.mu[i]));
        (mix(pa.e, pb.e), mu, Source::Mixed)
    } else {
        return (*base, Source::Default, given.restitution, given.mu_s);
    };
    let mut t = *base;
    t.beta = damping::beta_from_restitution(e);
    [t.mu_s, t.mu_r, t.mu_t, t.mu_v] = mu;
    (t, source, e, mu[0])
}

/// Hertz `E*`, `G*` of two bodies of (Young's modulus, Poisson ratio).
fn set_moduli(t: &mut PairCoeffs, (e1, nu1): (f64, f64), (e2, nu2): (f64, f64)) {
    t.e_star = contact::effective_youngs(e1, nu1, e2, nu2);
    t.g_star = contact::effective_shear(e1, nu1, e2, nu2);
}

/// `[[contact.pairs]]`: two known materials, each pair once, the
/// coefficients' ranges as in `[contact.pp]`.
fn entries(c: &mut Check, specs: &[schema::MaterialPair], mats: &MaterialValues) -> Vec<Entry> {
    let mut out: Vec<Entry> = Vec::new();
    for (i, s) in specs.iter().enumerate() {
        let mut base = p(&["contact", "pairs"]);
        base.push(Seg::Index(i));
        let at = |j: usize| [join(&base, &["materials"]), vec![Seg::Index(j)]].concat();
        let a = mats.lookup(c, at(0), &s.materials[0]);
        let b = mats.lookup(c, at(1), &s.materials[1]);
        let e = c.range(
            join(&base, &["restitution"]),
            s.restitution,
            0.0,
            true,
            1.0,
            "",
        );
        let mu = [
            c.non_negative(join(&base, &["mu_s"]), s.mu_s, ""),
            c.non_negative(join(&base, &["mu_r"]), s.mu_r, ""),
            c.non_negative(join(&base, &["mu_t"]), s.mu_t, ""),
            c.non_negative(join(&base, &["mu_v"]), s.mu_v, " s/m"),
        ];
        let (Some(a), Some(b)) = (a, b) else { continue };
        if out
            .iter()
            .any(|o| (o.a, o.b) == (a, b) || (o.a, o.b) == (b, a))
        {
            c.bad(
                join(&base, &["materials"]),
                format!(
                    "the pair \"{}\", \"{}\" is given by an earlier entry; give each pair once",
                    s.materials[0], s.materials[1]
                ),
            );
            continue;
        }
        let e = if e > 0.0 && e <= 1.0 { e } else { 1.0 };
        out.push(Entry { a, b, e, mu });
    }
    out
}

impl super::Setup {
    /// What `scree check` prints of the materials: each one, then the pair
    /// table of the materials with a density (restitution and `mu_s` of
    /// each pair, and where they came from). Nothing without `[[materials]]`.
    pub fn material_lines(&self) -> Vec<String> {
        if self.materials.is_empty() {
            return Vec::new();
        }
        let mut out = Vec::new();
        for (k, m) in self.materials.iter().enumerate() {
            let density = m
                .density
                .map_or("no density (walls only)".to_string(), |d| {
                    format!("density {d} kg/m^3")
                });
            out.push(format!("material {k} `{}`: {density}", m.name));
        }
        for r in &self.pair_rows {
            out.push(format!(
                "pair {} - {}: restitution {:.4}, mu_s {:.4} ({})",
                r.a,
                r.b,
                r.restitution,
                r.mu_s,
                r.source.name()
            ));
        }
        out
    }
}
