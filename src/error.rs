//! What the commands can fail with, and the one place where a failure
//! becomes the message users see and the process's exit status.

use crate::analysis::AnalysisError;
use crate::scenario::ScenarioErrors;
use std::path::PathBuf;

/// Exit status of a command whose input is wrong (scenario, arguments,
/// files it names).
pub const EXIT_INPUT: i32 = 2;
/// Exit status of a command that failed while working (writing results,
/// reading a finished run, drawing).
pub const EXIT_FAILED: i32 = 1;
/// Exit status of a run stopped by a blow-up.
pub const EXIT_BLOW_UP: i32 = 3;

/// A command's failure. Messages carry no `error:` prefix: [`Error::report`]
/// adds it, once per line.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The scenario or an override is wrong (every problem found, one a line).
    #[error("{}", scenario_lines(.0))]
    Scenario(#[from] ScenarioErrors),
    /// A file or folder the command names cannot be read, created, opened,
    /// locked or written (`action` says which, as in "cannot {action}").
    #[error("cannot {action} {}: {source}", path.display())]
    Io {
        /// What was tried: "read", "create directory", "open", "lock", "write".
        action: &'static str,
        /// The file or folder.
        path: PathBuf,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// A file the command reads is not valid TOML.
    #[error("{} is not valid TOML: {source}", path.display())]
    Toml {
        /// The file (a run directory's `scenario.toml`, a checkpoint).
        path: PathBuf,
        /// The parser's error, with its position.
        #[source]
        source: toml::de::Error,
    },
    /// The command line or a file it names cannot be used.
    #[error("{0}")]
    Input(String),
    /// A finished run cannot be read back or measured, or its report
    /// drawn or written (an input error where
    /// [`AnalysisError::is_input`]).
    #[error(transparent)]
    Analysis(#[from] AnalysisError),
    /// Something failed while the command worked.
    #[error("{0}")]
    Failed(String),
    /// The state of a run became unphysical; the message names step, time,
    /// particles, cause and where the inspection files are.
    #[error("{0}")]
    BlowUp(String),
    /// A run stopped by a signal after writing a checkpoint. The message
    /// states the facts; how to continue is the caller's to say (the
    /// command line adds its `scree resume DIR`).
    #[error(
        "stopped by {} at step {step} (t = {time} s); checkpoint written to {}",
        signal_name(*.signal),
        checkpoint.display()
    )]
    Interrupted {
        /// The signal's number (`SIGINT`, `SIGTERM`).
        signal: i32,
        /// The step the run stopped after.
        step: u64,
        /// The simulated time then (s).
        time: f64,
        /// The checkpoint written at that step.
        checkpoint: PathBuf,
        /// The run directory, which a resume continues.
        dir: PathBuf,
    },
    /// A set-up stopped by a signal before anything was written.
    #[error("stopped by {} {what}; nothing was written", signal_name(*.signal))]
    Stopped {
        /// The signal's number.
        signal: i32,
        /// What was stopped, as in "while placing the particles".
        what: String,
    },
    /// One or more named jobs failed (a combination of `scree reproduce`).
    #[error("{}", jobs_lines(.0))]
    Jobs(Vec<(String, Error)>),
}

fn signal_name(signal: i32) -> &'static str {
    if signal == signal_hook::consts::SIGINT {
        "SIGINT"
    } else {
        "SIGTERM"
    }
}

fn scenario_lines(e: &ScenarioErrors) -> String {
    e.lines()
}

fn jobs_lines(jobs: &[(String, Error)]) -> String {
    let lines: Vec<String> = jobs
        .iter()
        .flat_map(|(name, e)| {
            e.to_string()
                .lines()
                .map(|l| format!("{name}: {l}"))
                .collect::<Vec<_>>()
        })
        .collect();
    lines.join("\n")
}

impl Error {
    /// The process exit status for this failure.
    pub fn exit_code(&self) -> i32 {
        match self {
            Error::Scenario(_) | Error::Io { .. } | Error::Toml { .. } | Error::Input(_) => {
                EXIT_INPUT
            }
            Error::Analysis(e) if e.is_input() => EXIT_INPUT,
            Error::Analysis(_) | Error::Failed(_) | Error::Jobs(_) => EXIT_FAILED,
            Error::BlowUp(_) => EXIT_BLOW_UP,
            Error::Interrupted { signal, .. } | Error::Stopped { signal, .. } => 128 + signal,
        }
    }

    /// The text printed on stderr: every line of the message starts with
    /// `error: `, except for a stop by a signal, which is not an error of
    /// the run.
    pub fn report(&self) -> String {
        let text = match self {
            // the scenario's own rendering, one `error:` line per problem
            Error::Scenario(e) => return e.to_string(),
            Error::Interrupted { .. } | Error::Stopped { .. } => return self.to_string(),
            _ => self.to_string(),
        };
        let lines: Vec<String> = text.lines().map(|l| format!("error: {l}")).collect();
        lines.join("\n")
    }
}

/// `Error::Input` from anything printable.
pub fn input(m: impl std::fmt::Display) -> Error {
    Error::Input(m.to_string())
}

/// `Error::Failed` from anything printable.
pub fn failed(m: impl std::fmt::Display) -> Error {
    Error::Failed(m.to_string())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Loaded;

    #[test]
    fn every_line_has_one_prefix() {
        let e = Loaded::from_text("s.toml", "[run]\nduration = -1.0\ndt = -1.0\n", &[])
            .map(|_| ())
            .unwrap_err();
        let n = e.0.len();
        let e = Error::from(e);
        let r = e.report();
        assert_eq!(r.lines().count(), n, "{r}");
        assert!(
            r.lines()
                .all(|l| l.starts_with("error: ") && !l.contains("error: error:"))
        );
        assert_eq!(e.exit_code(), 2);
        let jobs = Error::Jobs(vec![("a".into(), e), ("b".into(), failed("x"))]);
        let r = jobs.report();
        assert!(r.ends_with("error: b: x"), "{r}");
        assert!(r.starts_with("error: a: s.toml"), "{r}");
        assert!(!r.contains("error: error:"), "{r}");
        assert_eq!(jobs.exit_code(), 1);
    }

    #[test]
    fn a_signal_stop_is_not_reported_as_an_error() {
        let e = Error::Interrupted {
            signal: signal_hook::consts::SIGTERM,
            step: 7,
            time: 0.5,
            checkpoint: "d/checkpoints/c.bin".into(),
            dir: "d".into(),
        };
        assert_eq!(e.exit_code(), 128 + 15);
        assert!(e.report().starts_with("stopped by SIGTERM at step 7"));
    }

    #[test]
    fn an_interrupted_run_states_facts_and_the_command_line_adds_how_to_go_on() {
        let e = Error::Interrupted {
            signal: signal_hook::consts::SIGINT,
            step: 7,
            time: 0.5,
            checkpoint: "d/checkpoints/c.bin".into(),
            dir: "d".into(),
        };
        let m = e.to_string();
        assert_eq!(
            m,
            "stopped by SIGINT at step 7 (t = 0.5 s); checkpoint written to d/checkpoints/c.bin"
        );
        assert_eq!(e.report(), m);
        assert!(!m.contains("scree"), "{m}");
        let printed = crate::cli::printed(&e);
        assert_eq!(printed, format!("{m}; continue with: scree resume d"));
    }

    #[test]
    fn an_io_error_keeps_its_source_and_path() {
        use std::error::Error as _;
        let d = crate::output::test_dir("error_io");
        let file = d.join("a-file");
        std::fs::write(&file, b"x").unwrap();
        // a directory below a plain file cannot be created
        let e = crate::driver::lock::RunLock::acquire(&file.join("run"), "test").unwrap_err();
        let Error::Io { action, path, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(
            (*action, path.as_path()),
            ("create directory", file.join("run").as_path())
        );
        let source = e.source().expect("the I/O error");
        assert!(
            source.downcast_ref::<std::io::Error>().is_some(),
            "{source:?}"
        );
        assert!(
            e.to_string().starts_with(&format!(
                "cannot create directory {}: ",
                file.join("run").display()
            )),
            "{e}"
        );
        assert_eq!(e.exit_code(), EXIT_INPUT);
    }

    #[test]
    fn an_analysis_error_keeps_its_chain_and_its_status() {
        use std::error::Error as _;
        let d = crate::output::test_dir("error_analysis");
        // no summary.json: not a run, an input error, the I/O error kept
        let e = crate::analysis::RunDir::open(&d)
            .err()
            .expect("no run there");
        assert!(matches!(e, AnalysisError::NoRun { .. }), "{e:?}");
        assert!(
            e.source()
                .and_then(|s| s.downcast_ref::<std::io::Error>())
                .is_some()
        );
        assert_eq!(Error::from(e).exit_code(), EXIT_INPUT);
        // a ragged series: the file, then what is wrong in it
        let p = d.join("series.csv");
        std::fs::write(&p, "a,b\n1\n").unwrap();
        let e = crate::analysis::Table::read(&p).unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: row 1: 1 cells, the header has 2", p.display())
        );
        let inner = e.source().expect("what is wrong inside");
        assert_eq!(inner.to_string(), "row 1: 1 cells, the header has 2");
        let inner = inner.downcast_ref::<Box<AnalysisError>>().map(|b| &**b);
        assert!(matches!(inner, Some(AnalysisError::Format(_))), "{inner:?}");
        let unfit = Error::from(AnalysisError::unfit("nothing was deleted"));
        assert_eq!(unfit.exit_code(), EXIT_FAILED);
    }
}
