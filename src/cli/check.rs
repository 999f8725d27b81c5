//! `scree check`: validate a scenario and print what follows from it.

use super::CheckArgs;
use crate::driver::{self, estimate};
use crate::error::Error;
use crate::scenario::{Loaded, report};

/// `scree check`: validates and prints the report (or its JSON).
pub fn check(a: &CheckArgs) -> Result<(), Error> {
    let loaded = Loaded::from_file(&a.scenario.scenario, &a.scenario.set)?;
    // before anything is placed
    let e = estimate::estimate(&loaded);
    if !a.json {
        for l in estimate::lines(&e) {
            println!("{l}");
        }
    }
    driver::admit(&loaded, &e, None, a.allow_large)?;
    let prep = super::placing::prepare(&loaded, e.particles, false)?;
    if a.json {
        let v = report::json(&prep, &e);
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        print!("{}", report::text(&loaded, &prep));
    }
    Ok(())
}
