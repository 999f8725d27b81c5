//! Scenario input: the TOML schema, `--set` overrides, validation with
//! line:column errors, and building a [`Simulation`] from it.

pub mod build;
pub mod derived;
pub mod load;
pub mod names;
pub mod report;
pub mod schema;
pub mod warnings;

pub use build::Setup;
pub use derived::Derived;
pub use load::{Location, Override, ScenarioError, ScenarioErrors};
pub use schema::Scenario;

use crate::insert::{self, GroupReport};
use crate::sim::Simulation;
use crate::walls::WallSet;
use load::Seg;

/// A scenario read from a file, with its overrides applied and checked.
#[derive(Clone, Debug)]
pub struct Loaded {
    /// Display name of the source (the file path).
    pub name: String,
    /// The file's text as read.
    pub text: String,
    /// The command line's overrides, in the order given.
    pub overrides: Vec<Override>,
    /// The scenario after overrides, parsed.
    pub scenario: Scenario,
    /// The scenario after overrides, as TOML (for summaries and checkpoints).
    pub resolved: toml::Table,
    /// Everything needed to start the simulation, before particles are placed.
    pub setup: Setup,
    /// The file it was read from ([`Self::from_file`]).
    pub source: Option<std::path::PathBuf>,
}

/// Makes each mesh wall's relative `file` relative to the scenario file's
/// folder `dir` instead of the working directory, in the scenario and in
/// its resolved table (which the run directory and checkpoints keep, so
/// that a resumed run finds the same file). Refuses, as `(wall index,
/// message)`, a path that TOML cannot hold (not UTF-8).
fn absolute_files(
    dir: Option<&std::path::Path>,
    s: &mut schema::Scenario,
    resolved: &mut toml::Table,
) -> Result<(), (usize, String)> {
    let Some(dir) = dir else { return Ok(()) };
    // a bare file name's parent is the empty path, which `absolute` refuses:
    // it means the working directory
    let dir = if dir.as_os_str().is_empty() {
        std::path::Path::new(".")
    } else {
        dir
    };
    // `absolute` fails only without a working directory (deleted under
    // us); the mesh reader then names the relative path it cannot open
    let dir = std::path::absolute(dir).unwrap_or_else(|_| dir.to_path_buf());
    let tables = resolved.get_mut("walls").and_then(|w| w.as_array_mut());
    let mut tables = tables
        .map(|t| t.iter_mut().collect::<Vec<_>>())
        .unwrap_or_default();
    for (k, w) in s.walls.iter_mut().enumerate() {
        let Some(f) = &w.file else { continue };
        let p = std::path::Path::new(f);
        if p.is_absolute() {
            continue;
        }
        let full = dir.join(p);
        let Some(full) = full.to_str().map(str::to_string) else {
            return Err((
                k,
                format!(
                    "value {f:?} is relative to the scenario file's folder {}, whose name is not UTF-8, which the run directory's scenario.toml cannot store; give the mesh as an absolute path, or move the scenario to a folder with a UTF-8 name",
                    dir.display()
                ),
            ));
        };
        if let Some(t) = tables.get_mut(k).and_then(|t| t.as_table_mut()) {
            t.insert("file".into(), toml::Value::String(full.clone()));
        }
        w.file = Some(full);
    }
    Ok(())
}

impl Loaded {
    /// Parses and checks `text` (named `name` in messages) with `--set` overrides.
    /// Relative mesh paths are taken from the folder of `name`.
    pub fn from_text(name: &str, text: &str, sets: &[String]) -> Result<Self, ScenarioErrors> {
        Self::from_text_in(name, std::path::Path::new(name).parent(), text, sets)
    }

    /// [`Self::from_text`] with relative mesh paths taken from `dir`.
    #[allow(clippy::result_large_err)]
    fn from_text_in(
        name: &str,
        dir: Option<&std::path::Path>,
        text: &str,
        sets: &[String],
    ) -> Result<Self, ScenarioErrors> {
        let overrides = sets
            .iter()
            .map(|s| Override::parse(s))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| ScenarioErrors(vec![e]))?;
        let (mut scenario, mut resolved) = load::parse(name, text, &overrides)?;
        // the values as the user gave them, before mesh paths are made absolute
        let given = resolved.clone();
        let error_at =
            |path: &[Seg], message| load::error_at(name, text, &overrides, &given, path, message);
        if let Err((k, message)) = absolute_files(dir, &mut scenario, &mut resolved) {
            let path = [
                Seg::Key("walls".into()),
                Seg::Index(k),
                Seg::Key("file".into()),
            ];
            return Err(ScenarioErrors(vec![error_at(&path, message)]));
        }
        let setup = build::build(&scenario).map_err(|issues| {
            ScenarioErrors(
                issues
                    .into_iter()
                    .map(|(path, message)| error_at(&path, message))
                    .collect(),
            )
        })?;
        Ok(Loaded {
            name: name.to_string(),
            text: text.to_string(),
            overrides,
            scenario,
            resolved,
            setup,
            source: None,
        })
    }

    /// Reads a scenario file: a regular file of at most
    /// [`crate::files::SCENARIO_CAP`] bytes.
    pub fn from_file(path: &std::path::Path, sets: &[String]) -> Result<Self, ScenarioErrors> {
        let name = path.display().to_string();
        let text = crate::files::read_text(path, crate::files::SCENARIO_CAP).map_err(|e| {
            ScenarioErrors(vec![ScenarioError {
                location: Location::file(&name),
                key: String::new(),
                value: None,
                message: format!("cannot read the scenario file: {e}"),
            }])
        })?;
        let mut loaded = Self::from_text_in(&name, path.parent(), &text, sets)?;
        loaded.source = Some(path.to_path_buf());
        Ok(loaded)
    }

    /// The files this scenario reads, each with what it is in words: the
    /// scenario file (if read from one) and each mesh wall's file.
    pub fn inputs(&self) -> Vec<(std::path::PathBuf, String)> {
        let scenario = self
            .source
            .iter()
            .map(|p| (p.clone(), "the scenario file".to_string()));
        let meshes = self.scenario.walls.iter().filter_map(|w| {
            let f = w.file.as_ref()?;
            Some((f.into(), format!("the mesh of wall `{}`", w.name)))
        });
        scenario.chain(meshes).collect()
    }

    fn error_at(&self, path: &[Seg], message: String) -> ScenarioErrors {
        ScenarioErrors(vec![load::error_at(
            &self.name,
            &self.text,
            &self.overrides,
            &self.resolved,
            path,
            message,
        )])
    }

    /// Places the particles and derives the checked quantities; refuses a
    /// `dt` above `run.max_dt_fraction` of the critical time unless
    /// `run.allow_large_dt`.
    pub fn prepare(&self) -> Result<Prepared, ScenarioErrors> {
        self.prepare_with(&mut |_| true)
    }

    /// [`Self::prepare`], reporting the particles placed so far to
    /// `progress` ([`insert::insert_with`]), which stops the placement by
    /// returning false.
    pub fn prepare_with(
        &self,
        progress: &mut dyn FnMut(u64) -> bool,
    ) -> Result<Prepared, ScenarioErrors> {
        let walls = WallSet::new(self.setup.walls.clone());
        let groups = &self.setup.groups;
        let (particles, reports) = insert::insert_with(groups, &walls, self.setup.seed, progress)
            .map_err(|e| {
            let path = [Seg::Key("particles".into()), Seg::Index(e.group)];
            self.error_at(&path, e.message)
        })?;
        let run = &self.scenario.run;
        let mut derived = derived::derive(
            &self.setup,
            &particles,
            run.max_dt_fraction,
            run.reference_speed,
        );
        if self.setup.law.normal == crate::contact::NormalModel::Hooke {
            // a material's moduli belong to the Hertz law
            for (k, m) in self.scenario.materials.iter().enumerate() {
                if m.youngs_modulus.is_some() || m.poisson_ratio.is_some() {
                    derived.notes.push(format!(
                        "contact.normal = \"hooke\" reads no Young's modulus or Poisson ratio: those of materials[{k}] (`{}`) are unused",
                        m.name
                    ));
                }
            }
        }
        let dt_error = (derived.dt_fraction > run.max_dt_fraction).then(|| {
            format!(
                "value {} s is {:.3} of the critical time {:.4e} s (shortest spring half-period of the smallest particles); \
                 allowed: at most run.max_dt_fraction = {} of it. Fix: set run.dt <= {:.4e} s, or run.allow_large_dt = true to run anyway",
                self.setup.params.dt, derived.dt_fraction, derived.critical_time, run.max_dt_fraction, derived.dt_max
            )
        });
        if let Some(msg) = &dt_error
            && !run.allow_large_dt
        {
            return Err(self.error_at(
                &[Seg::Key("run".into()), Seg::Key("dt".into())],
                msg.clone(),
            ));
        }
        let mut sim_setup = self.setup.clone();
        sim_setup.params.skin = derived.skin;
        let mut sim = Simulation::with_tables(
            sim_setup.params,
            sim_setup.law,
            sim_setup.tables,
            particles,
            walls,
        );
        sim.state.flow = self.flow_of(&sim.state.particles);
        Ok(Prepared {
            sim,
            reports,
            derived,
            dt_warning: dt_error,
        })
    }
}

impl Loaded {
    /// The scenario's inflows and outflows for a run that starts with `p`.
    pub fn flow_of(&self, p: &crate::state::Particles) -> crate::flow::Flow {
        crate::flow::Flow::new(
            self.setup.inflows.clone(),
            self.setup.outflows.clone(),
            p,
            self.scenario
                .materials
                .iter()
                .map(|m| m.name.clone())
                .collect(),
        )
    }
}

/// A simulation ready to run, with what insertion placed.
#[derive(Clone, Debug)]
pub struct Prepared {
    /// The simulation at time 0, particles placed.
    pub sim: Simulation,
    /// What insertion placed, per `[[particles]]` group.
    pub reports: Vec<GroupReport>,
    /// What `scree check` prints.
    pub derived: Derived,
    /// Set when dt is too large but `run.allow_large_dt` let it through.
    pub dt_warning: Option<String>,
}

#[cfg(test)]
mod located;
#[cfg(test)]
mod tests;
