//! What the commands can fail with, and the one place where a failure
//! becomes the message users see and the process's exit status.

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
    /// The command line or a file it names cannot be used.
    #[error("{0}")]
    Input(String),
    /// Something failed while the command worked.
    #[error("{0}")]
    Failed(String),
    /// The state of a run became unphysical; the message names step, time,
    /// particles, cause and where the inspection files are.
    #[error("{0}")]
    BlowUp(String),
    /// A run stopped by a signal after writing a checkpoint.
    #[error(
        "stopped by {} at step {step} (t = {time} s); checkpoint written to {}; continue with: scree resume {}",
        signal_name(*.signal),
        checkpoint.display(),
        dir.display()
    )]
    Interrupted {
        signal: i32,
        step: u64,
        time: f64,
        checkpoint: PathBuf,
        dir: PathBuf,
    },
    /// A set-up stopped by a signal before anything was written.
    #[error("stopped by {} {what}; nothing was written", signal_name(*.signal))]
    Stopped { signal: i32, what: String },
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
    let lines: Vec<String> = e.0.iter().map(ToString::to_string).collect();
    lines.join("\n")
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
            Error::Scenario(_) | Error::Input(_) => EXIT_INPUT,
            Error::Failed(_) | Error::Jobs(_) => EXIT_FAILED,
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
}
