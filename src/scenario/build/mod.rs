//! From a parsed [`Scenario`] to the engine's types, checking every value
//! on the way (ranges, required keys of each kind, consistency).
//!
//! One validator per section; each records its problems in a shared
//! collector and goes on, so that all problems are reported together.

mod check;
mod contact;
mod flow;
pub mod furnace;
mod materials;
mod mesh;
mod motion;
mod particles;
mod placement;
mod sections;
mod walls;

use super::load::Seg;
use super::schema::Scenario;
use crate::contact::{ContactLaw, PairCoeffs, Tables};
use crate::flow::{InflowSpec, Outflow};
use crate::insert::Group;
use crate::output::series::{self, Owner};
use crate::sim::SimParams;
use crate::walls::Wall;
use check::{Check, IntRange, item, p};

pub use materials::{MaterialInfo, PairRow, Source};

/// Everything needed to start a simulation, before particles are placed.
#[derive(Clone, Debug)]
pub struct Setup {
    /// The step's parameters (time step, gravity, neighbour skin).
    pub params: SimParams,
    /// The contact law's choice of sub-models.
    pub law: ContactLaw,
    /// `[contact.pp]` and `[contact.wp]` (of material 0 on wall 0).
    pub pp: PairCoeffs,
    /// The default wall-particle coefficients.
    pub wp: PairCoeffs,
    /// The pair tables of every material pair and wall kind.
    pub tables: Tables,
    /// The `[[materials]]` in order (index = position; empty: one implicit
    /// material, index 0).
    pub materials: Vec<MaterialInfo>,
    /// The pair table as `scree check` prints it.
    pub pair_rows: Vec<PairRow>,
    /// The walls, in scenario order.
    pub walls: Vec<Wall>,
    /// The `[[particles]]` groups placed at the start, in order.
    pub groups: Vec<Group>,
    /// Particles added during the run, and where they leave.
    pub inflows: Vec<InflowSpec>,
    /// The outflows, in scenario order.
    pub outflows: Vec<Outflow>,
    /// Simulated time to run (s).
    pub duration: f64,
    /// Seed of the random streams.
    pub seed: u64,
    /// Skin was given explicitly (otherwise derived from the smallest radius).
    pub skin_given: bool,
}

impl Setup {
    /// The index of the material `name` (its position in `[[materials]]`),
    /// if the scenario has it; [`Self::materials`] gives its density.
    pub fn material_index(&self, name: &str) -> Option<u16> {
        self.materials
            .iter()
            .position(|m| m.name == name)
            .map(|i| i as u16)
    }
}

/// A problem with one key.
pub type Issue = (Vec<Seg>, String);

/// Largest `max_attempts` accepted (placement tries per particle).
pub const MAX_ATTEMPTS: u64 = 1_000_000;

/// `particles.count`: at least one, and few enough for 32-bit particle ids.
const COUNT: IntRange = IntRange {
    lo: 1,
    hi: u32::MAX as u64 / 2,
    unit: "",
};
/// `particles.max_attempts`.
const ATTEMPTS: IntRange = IntRange {
    lo: 1,
    hi: MAX_ATTEMPTS,
    unit: "",
};
/// `checkpoint.keep`.
const KEEP: IntRange = IntRange {
    lo: 1,
    hi: 1000,
    unit: "",
};
/// `checks.scan_interval`.
const SCAN_INTERVAL: IntRange = IntRange {
    lo: 1,
    hi: 1_000_000,
    unit: "steps",
};
/// `run.seed`: TOML's integers are signed 64-bit ones.
const SEED: IntRange = IntRange {
    lo: 0,
    hi: i64::MAX as u64,
    unit: "",
};
/// `neighbor.reorder_interval` (0: never).
const REORDER_INTERVAL: IntRange = IntRange {
    lo: 0,
    hi: u64::MAX,
    unit: "steps",
};

/// The allowed values of the integer key at `path` (list indices aside),
/// for messages about values that are not whole numbers of that range.
pub(crate) fn integer_range(path: &[Seg]) -> Option<IntRange> {
    let keys: Vec<&str> = path
        .iter()
        .filter_map(|s| match s {
            Seg::Key(k) => Some(k.as_str()),
            Seg::Index(_) => None,
        })
        .collect();
    Some(match keys.as_slice() {
        ["run", "seed"] => SEED,
        ["neighbor", "reorder_interval"] => REORDER_INTERVAL,
        ["checkpoint", "keep"] => KEEP,
        ["checks", "scan_interval"] => SCAN_INTERVAL,
        ["particles", "count"] => COUNT,
        ["particles", "max_attempts"] => ATTEMPTS,
        _ => return None,
    })
}

/// Refuses names that would give two `series.csv` columns one name
/// (walls `floor` and `floor_model` both give `floor_model_power`): the
/// columns are those [`series::columns`] lays out, so none escapes.
fn series_names(c: &mut Check, s: &Scenario) {
    let layout = series::Layout {
        walls: s.walls.iter().map(|w| w.name.clone()).collect(),
        audit: s.output.energy_audit,
        materials: s.materials.iter().map(|m| m.name.clone()).collect(),
        inflows: s.inflows.iter().map(|f| f.name.clone()).collect(),
    };
    let entry = |o: Owner| -> Option<(&str, usize, &str)> {
        match o {
            Owner::Fixed => None,
            Owner::Wall(k) => Some(("walls", k, &s.walls[k].name)),
            Owner::Material(k) => Some(("materials", k, &s.materials[k].name)),
            Owner::Inflow(k) => Some(("inflows", k, &s.inflows[k].name)),
        }
    };
    for (column, earlier, later) in series::collisions(&layout) {
        let (first, second) = (entry(earlier), entry(later));
        // the entry to rename: not a fixed column, else the later one
        let Some((section, k, name)) = second.or(first) else {
            continue;
        };
        let other = match (first, second) {
            (Some((s1, k1, n1)), Some(_)) => {
                if s1 == section && n1 == name {
                    // a repeated name, refused by its section's validator
                    continue;
                }
                format!("for {s1}[{k1}] \"{n1}\"; rename one of them")
            }
            _ => "as one of series.csv's own columns; rename it".to_string(),
        };
        c.bad(
            item(section, k).into_iter().chain(p(&["name"])).collect(),
            format!(
                "value \"{name}\": its series.csv column {column} would also be written {other}"
            ),
        );
    }
}

/// Checks every value and converts. All problems are returned at once.
pub fn build(s: &Scenario) -> Result<Setup, Vec<Issue>> {
    let mut c = Check::default();
    // a furnace adds its walls and inflows, then all is checked as one
    let expanded = furnace::expand(&mut c, s);
    let s = expanded.as_ref().unwrap_or(s);
    let run = sections::run(&mut c, &s.run);
    sections::neighbor(&mut c, &s.neighbor);
    let contact = contact::contact(&mut c, &s.contact);
    sections::output(&mut c, &s.output);
    sections::checkpoint(&mut c, &s.checkpoint);
    sections::checks(&mut c, &s.checks);
    let walls = walls::walls(&mut c, &s.walls);
    let mats = materials::materials(&mut c, &s.materials, &s.contact);
    let normal = contact.law.map(|l| l.normal);
    let pair_kinds = (&contact.pp, &contact.wp);
    let (tables, pair_rows) =
        materials::tables(&mut c, &s.contact, normal, pair_kinds, &mats, &s.walls);
    let groups = particles::particles(&mut c, &s.particles, &walls, &mats, !s.inflows.is_empty());
    let inflows = flow::inflows(&mut c, &s.inflows, &s.materials, s.run.seed);
    let outflows = flow::outflows(&mut c, &s.outflows);
    series_names(&mut c, s);
    if !c.issues.is_empty() {
        return Err(c.issues);
    }
    let rmin = groups
        .iter()
        .map(|g| g.radius.bounds().0)
        .chain(inflows.iter().map(|f| f.radius.bounds().0))
        .fold(f64::INFINITY, f64::min);
    Ok(Setup {
        params: SimParams {
            dt: run.dt,
            gravity: run.gravity,
            skin: s.neighbor.skin.unwrap_or(0.5 * rmin),
            reorder_interval: s.neighbor.reorder_interval,
            energy_audit: s.output.energy_audit,
            velocity_at_force: run.velocity_at_force,
        },
        law: contact
            .law
            .expect("a model name that is not allowed is an issue"),
        pp: contact.pp,
        wp: contact.wp,
        tables,
        materials: mats.infos,
        pair_rows,
        walls,
        groups,
        inflows,
        outflows,
        duration: run.duration,
        seed: s.run.seed,
        skin_given: s.neighbor.skin.is_some(),
    })
}
