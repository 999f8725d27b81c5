//! The typed parts of a refused scenario: where each problem is (file
//! line and column, override, job), its key and the value found there.

use super::Location;
use super::tests::{BOX, refused_errors as refused};
use toml::Value;

/// 1-based line and column of the first `needle` in `text`, plus `skip`
/// characters.
fn position(text: &str, needle: &str, skip: usize) -> (usize, usize) {
    let at = text.find(needle).expect("in the text") + skip;
    let line = text[..at].matches('\n').count() + 1;
    let column = at - text[..at].rfind('\n').map_or(0, |k| k + 1) + 1;
    (line, column)
}

#[test]
fn a_bad_value_in_the_file_has_its_line_column_and_value() {
    let text = BOX.replace("mu_s = 0.5\n\n[contact.wp]", "mu_s = -0.5\n\n[contact.wp]");
    let e = refused(&text, &[]);
    let x = &e.0[0];
    let (line, column) = position(&text, "-0.5", 0);
    assert_eq!(
        x.location,
        Location::File {
            file: "s.toml".into(),
            line: Some(line),
            column: Some(column),
        }
    );
    assert_eq!(x.key, "contact.pp.mu_s");
    assert_eq!(x.value, Some(Value::Float(-0.5)));
    assert_eq!(
        x.location.in_file(),
        Some(("s.toml", Some(line), Some(column)))
    );
    assert!(
        x.to_string()
            .starts_with(&format!("s.toml:{line}:{column}: `contact.pp.mu_s`: ")),
        "{x}"
    );
}

#[test]
fn an_unknown_key_is_located_at_the_key_with_its_value() {
    let text = BOX.replace("ks = 3.0e3", "ks = 3.0e3\nbendin = \"rsr\"");
    let e = refused(&text, &[]);
    let x = &e.0[0];
    let (line, column) = position(&text, "bendin", 0);
    assert_eq!(x.key, "contact.bendin");
    assert_eq!(
        x.location,
        Location::File {
            file: "s.toml".into(),
            line: Some(line),
            column: Some(column),
        }
    );
    assert_eq!(x.value, Some(Value::String("rsr".into())));
}

#[test]
fn an_override_is_the_location_and_its_value_the_value() {
    let e = refused(BOX, &["contact.pp.restitution=1.5"]);
    let x = &e.0[0];
    assert_eq!(
        x.location,
        Location::Override {
            raw: "contact.pp.restitution=1.5".into()
        }
    );
    assert_eq!(x.location.in_file(), None);
    assert_eq!(x.key, "contact.pp.restitution");
    assert_eq!(x.value, Some(Value::Float(1.5)));
    assert!(
        x.to_string()
            .starts_with("--set contact.pp.restitution=1.5: `contact.pp.restitution`: "),
        "{x}"
    );
    // a list element selected by name: the value below it, as typed
    let e = refused(BOX, &["walls.floor.normal=[0, 0]"]);
    let x = &e.0[0];
    assert_eq!(x.key, "walls[0].normal");
    let want: Value = toml::from_str::<toml::Table>("v = [0, 0]").unwrap()["v"].clone();
    assert_eq!(x.value, Some(want));
    // an override that cannot be set has no position either
    let e = refused(BOX, &["run.dt.x=1"]);
    assert!(matches!(&e.0[0].location, Location::Override { raw } if raw == "run.dt.x=1"));
}

#[test]
fn a_whole_text_problem_has_a_position_and_no_key_or_value() {
    let e = refused("[run]\nduration = = 1\n", &[]);
    let x = &e.0[0];
    assert!(x.key.is_empty() && x.value.is_none(), "{x:?}");
    assert!(
        matches!(&x.location, Location::File { line: Some(2), .. }),
        "{x:?}"
    );
}

#[test]
fn a_job_wraps_the_location_and_a_stored_text_drops_the_position() {
    let text = BOX.replace("dt = 2e-5", "dt = -1.0");
    let e = refused(&text, &[]).in_job("nrd-ssr");
    let x = &e.0[0];
    let (line, column) = position(&text, "-1.0", 0);
    let Location::Job { job, within } = &x.location else {
        panic!("{x:?}")
    };
    assert_eq!(job, "nrd-ssr");
    assert_eq!(
        **within,
        Location::File {
            file: "s.toml".into(),
            line: Some(line),
            column: Some(column),
        }
    );
    assert_eq!(
        x.location.in_file(),
        Some(("s.toml", Some(line), Some(column)))
    );
    assert!(
        x.to_string()
            .starts_with(&format!("nrd-ssr: s.toml:{line}:{column}: `run.dt`: ")),
        "{x}"
    );
    assert_eq!(x.value, Some(Value::Float(-1.0)));
    let e = refused(&text, &[]).located_at("run/summary.json");
    assert_eq!(e.0[0].location, Location::file("run/summary.json"));
    assert_eq!(e.0[0].value, Some(Value::Float(-1.0)));
    assert!(
        e.0[0]
            .to_string()
            .starts_with("run/summary.json: `run.dt`: ")
    );
}
