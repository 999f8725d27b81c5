//! Whole-run throughput on fixed cases, for 1 and N threads (`scree bench`).
//!
//! Each case is a scenario file of `bench/` (or `scenarios/`), built into
//! the binary so that the bench runs from any directory. The bench prepares the case's
//! starting state once (fill, settle, start turning), then times a fixed
//! number of steps from a clone of it under each thread count, so every
//! thread count measures the same physics.

mod measure;
mod prepare;

pub use crate::machine::clock_probe;
pub use measure::{BenchRow, cpu_seconds, measure, peak_rss_bytes, reset_peak_rss};
pub use prepare::prepare;

/// One benchmark case.
pub struct Case {
    /// The case's name, as `scree bench --case` takes it.
    pub name: &'static str,
    /// The scenario's path in the repository, for messages and the cache key.
    pub file: &'static str,
    /// The scenario's text, built in.
    pub text: &'static str,
    /// Simulated time (s) the preparation runs to before timing starts.
    pub prepare_until: f64,
    /// Copies of the prepared bed along the drum axis (the long drum).
    pub copies: usize,
    /// Timed steps when `--steps` is not given.
    pub default_steps: u64,
    /// The bytes of the mesh file of the case's wall `drum`, built in.
    pub mesh: Option<&'static [u8]>,
}

const DRUM: &str = include_str!("../../bench/drum.toml");
const DRUM_FEED: &str = include_str!("../../bench/drum-feed.toml");

/// Every built-in benchmark case.
pub const CASES: &[Case] = &[
    Case {
        name: "drum",
        file: "bench/drum.toml",
        text: DRUM,
        prepare_until: 0.6,
        copies: 1,
        default_steps: 5000,
        mesh: None,
    },
    Case {
        name: "drum-mesh",
        file: "bench/drum-mesh.toml",
        text: include_str!("../../bench/drum-mesh.toml"),
        prepare_until: 0.6,
        copies: 1,
        default_steps: 5000,
        mesh: Some(include_bytes!("../../scenarios/meshes/drum-60.stl")),
    },
    Case {
        name: "long-drum",
        file: "bench/drum.toml",
        text: DRUM,
        prepare_until: 0.6,
        copies: 30,
        default_steps: 500,
        mesh: None,
    },
    Case {
        name: "drum-feed",
        file: "bench/drum-feed.toml",
        text: DRUM_FEED,
        prepare_until: 0.6,
        copies: 1,
        default_steps: 5000,
        mesh: None,
    },
    Case {
        name: "long-drum-feed",
        file: "bench/drum-feed.toml",
        text: DRUM_FEED,
        prepare_until: 0.6,
        copies: 30,
        default_steps: 500,
        mesh: None,
    },
    Case {
        name: "ledge",
        file: "scenarios/ledge.toml",
        text: include_str!("../../scenarios/ledge.toml"),
        // the outer sections go at 0.5 s: the window has the pile on the
        // ledge and the material over the removed sections falling
        prepare_until: 0.55,
        copies: 1,
        default_steps: 20000,
        mesh: None,
    },
    Case {
        name: "box-2m",
        file: "bench/box-2m.toml",
        text: include_str!("../../bench/box-2m.toml"),
        prepare_until: 0.002,
        copies: 1,
        default_steps: 20,
        mesh: None,
    },
];

/// Cases run when no `--case` is given (box-2m needs minutes and ~2 GB).
pub const DEFAULT_CASES: &[&str] = &["drum", "drum-mesh", "long-drum", "ledge"];

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    /// The built-in scenarios are the repository's files and valid, so a
    /// bench needs no files where it runs.
    #[test]
    fn every_case_is_built_in_and_valid() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        for c in CASES {
            let file = std::fs::read_to_string(root.join(c.file)).unwrap();
            assert_eq!(c.text, file, "{}", c.name);
            crate::scenario::Loaded::from_text(c.file, c.text, &[]).unwrap();
        }
        for n in DEFAULT_CASES {
            assert!(CASES.iter().any(|c| c.name == *n), "{n}");
        }
    }
}
