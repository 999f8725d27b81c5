//! Reading a scenario: TOML text, `--set` overrides, and errors that point
//! at the key, its value and its line:column.

use super::schema::Scenario;
use std::fmt;
use toml::Value;

/// One step of a key path: a table key or an array index.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Seg {
    /// A table key.
    Key(String),
    /// An array index (0-based).
    Index(usize),
}

/// Renders a key path as `walls[1].rotation.rpm`.
pub fn path_string(path: &[Seg]) -> String {
    let mut s = String::new();
    for seg in path {
        match seg {
            Seg::Key(k) => {
                if !s.is_empty() {
                    s.push('.');
                }
                s.push_str(k);
            }
            Seg::Index(i) => s.push_str(&format!("[{i}]")),
        }
    }
    s
}

/// Parses `walls[1].rotation.rpm` or `walls.1.rotation.rpm`; refuses a
/// key with an empty part (`run..dt`), an unclosed or stray bracket
/// (`walls[0.scale`) or a bracket that holds no whole number, saying which.
pub fn parse_path(s: &str) -> Result<Vec<Seg>, String> {
    let mut out = Vec::new();
    for part in s.split('.') {
        let (name, mut rest) = part
            .split_once('[')
            .map_or((part, None), |(a, b)| (a, Some(b)));
        if name.contains(']') {
            return Err(format!("`{part}` has a `]` with no `[` before it"));
        }
        if name.is_empty() && rest.is_none() {
            return Err(format!(
                "key `{s}` has an empty part; give KEY as a.b.c, walls[0].scale or walls.NAME.scale"
            ));
        }
        if !name.is_empty() {
            match name.parse::<usize>() {
                Ok(i) => out.push(Seg::Index(i)),
                Err(_) => out.push(Seg::Key(name.to_string())),
            }
        }
        while let Some(r) = rest {
            let Some((idx, after)) = r.split_once(']') else {
                return Err(format!("`{part}` has a `[` with no `]` after it"));
            };
            let i = idx.parse::<usize>().map_err(|_| {
                format!("`[{idx}]` in `{part}` is not a list index; allowed: a whole number >= 0, as in walls[0]")
            })?;
            out.push(Seg::Index(i));
            rest = match after.strip_prefix('[') {
                Some(more) => Some(more),
                None if after.is_empty() => None,
                None => {
                    return Err(format!(
                        "`{after}` follows `]` in `{part}`; a key goes after a dot, as in walls[0].scale"
                    ));
                }
            };
        }
    }
    Ok(out)
}

/// Where in the user's input a scenario problem is.
#[derive(Clone, Debug, PartialEq)]
pub enum Location {
    /// In the scenario named `file` (its path, or how scree names a text
    /// it read from elsewhere), at `line` and `column` (1-based) where the
    /// problem has a place in the text.
    File {
        /// The scenario's name in messages.
        file: String,
        /// 1-based line.
        line: Option<usize>,
        /// 1-based column, in bytes from the line's start.
        column: Option<usize>,
    },
    /// In the `--set KEY=VALUE` override `raw`, as given.
    Override {
        /// The override's text, `KEY=VALUE`.
        raw: String,
    },
    /// In the scenario of the job `job` of a model matrix (`scree
    /// reproduce`), at `within`.
    Job {
        /// The job's (combination's) name.
        job: String,
        /// Where in that job's scenario.
        within: Box<Location>,
    },
    /// Nowhere in particular.
    None,
}

impl Location {
    /// A file without a position in it.
    pub fn file(file: impl Into<String>) -> Self {
        Location::File {
            file: file.into(),
            line: None,
            column: None,
        }
    }

    /// The file location this one is, or is inside (a job's), if any.
    pub fn in_file(&self) -> Option<(&str, Option<usize>, Option<usize>)> {
        match self {
            Location::File { file, line, column } => Some((file, *line, *column)),
            Location::Job { within, .. } => within.in_file(),
            Location::Override { .. } | Location::None => None,
        }
    }
}

/// `file.toml:12:5`, `file.toml`, `--set KEY=VALUE`, `JOB: ...`; nothing
/// for [`Location::None`].
impl fmt::Display for Location {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Location::File {
                file,
                line: Some(l),
                column: Some(c),
            } => write!(f, "{file}:{l}:{c}"),
            Location::File {
                file,
                line: Some(l),
                column: None,
            } => write!(f, "{file}:{l}"),
            Location::File { file, .. } => f.write_str(file),
            Location::Override { raw } => write!(f, "--set {raw}"),
            Location::Job { job, within } => write!(f, "{job}: {within}"),
            Location::None => Ok(()),
        }
    }
}

/// An error in a scenario: where it is, which key, the value found there
/// and what is wrong with it.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioError {
    /// Where the problem is: the file position of the key, or the override
    /// that set it.
    pub location: Location,
    /// The key path, e.g. `contact.pp.restitution` (empty for a problem of
    /// the whole text).
    pub key: String,
    /// The value at `key` after overrides, where the scenario has one.
    pub value: Option<Value>,
    /// What is wrong, and what is allowed.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.location != Location::None {
            write!(f, "{}: ", self.location)?;
        }
        if self.key.is_empty() {
            write!(f, "{}", self.message)
        } else {
            write!(f, "`{}`: {}", self.key, self.message)
        }
    }
}

impl std::error::Error for ScenarioError {}

/// All errors found in a scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct ScenarioErrors(pub Vec<ScenarioError>);

impl fmt::Display for ScenarioErrors {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (k, e) in self.0.iter().enumerate() {
            if k > 0 {
                writeln!(f)?;
            }
            write!(f, "error: {e}")?;
        }
        Ok(())
    }
}

impl std::error::Error for ScenarioErrors {}

impl ScenarioErrors {
    /// The problems one a line, without the `error: ` prefix that
    /// [`Display`](fmt::Display) gives each.
    pub fn lines(&self) -> String {
        let lines: Vec<String> = self.0.iter().map(ToString::to_string).collect();
        lines.join("\n")
    }

    /// The errors of a scenario text that scree rebuilt or stored (the
    /// `scenario` of a `summary.json`, the text in a checkpoint), located
    /// at `place` by key alone: a line:column in a text the user never
    /// sees would point nowhere.
    pub fn located_at(mut self, place: &str) -> Self {
        for e in &mut self.0 {
            e.location = Location::file(place);
        }
        self
    }

    /// The errors of the scenario of job `job` of a model matrix, each
    /// located in that job.
    pub fn in_job(mut self, job: &str) -> Self {
        for e in &mut self.0 {
            let within = std::mem::replace(&mut e.location, Location::None);
            e.location = Location::Job {
                job: job.to_string(),
                within: Box::new(within),
            };
        }
        self
    }
}

/// The value at `path` below `v`; a key segment on a list selects the
/// element whose `name` is that key.
pub fn value_at<'a>(v: &'a Value, path: &[Seg]) -> Option<&'a Value> {
    let Some((seg, rest)) = path.split_first() else {
        return Some(v);
    };
    let next = match (seg, v) {
        (Seg::Key(k), Value::Table(t)) => t.get(k),
        (Seg::Key(k), Value::Array(a)) => a
            .iter()
            .find(|e| e.get("name").and_then(Value::as_str) == Some(k.as_str())),
        (Seg::Index(i), Value::Array(a)) => a.get(*i),
        _ => None,
    }?;
    value_at(next, rest)
}

/// [`value_at`] in a table, cloned; none for the empty path (the whole
/// scenario is no value of a key).
pub fn table_value(t: &toml::Table, path: &[Seg]) -> Option<Value> {
    let (first, rest) = path.split_first()?;
    let Seg::Key(k) = first else { return None };
    value_at(t.get(k)?, rest).cloned()
}

/// A `--set KEY=VALUE` override.
#[derive(Clone, Debug, PartialEq)]
pub struct Override {
    /// The override as given.
    pub raw: String,
    /// The key path.
    pub path: Vec<Seg>,
    /// The value, parsed as TOML.
    pub value: Value,
}

impl Override {
    /// Parses `KEY=VALUE`; VALUE is read as TOML (`0.5`, `true`, `[0, 0, -9.81]`,
    /// `"text"`) and otherwise taken as a bare string (`rd`).
    // a refused override is the cold path: its error carries location and value whole
    #[allow(clippy::result_large_err)]
    pub fn parse(raw: &str) -> Result<Self, ScenarioError> {
        let err = |m: &str| ScenarioError {
            location: Location::Override {
                raw: raw.to_string(),
            },
            key: String::new(),
            value: None,
            message: m.to_string(),
        };
        let (k, v) = raw
            .split_once('=')
            .ok_or_else(|| err("expected KEY=VALUE, e.g. --set run.duration=0.5"))?;
        if k.trim().is_empty() {
            return Err(err("empty key"));
        }
        let path = parse_path(k.trim()).map_err(|m| err(&m))?;
        let v = v.trim();
        let value = match toml::from_str::<toml::Table>(&format!("v = {v}")) {
            // more than the one key: the value's line break started another
            Ok(t) if t.len() > 1 => {
                return Err(err(
                    "the value holds more than one TOML value (a line break in it?); give one value after `=`",
                ));
            }
            Ok(mut t) => t.remove("v").unwrap_or(Value::String(v.to_string())),
            // an integer key's value past TOML's integers: its range
            Err(e) if too_large(e.message()) && super::build::integer_range(&path).is_some() => {
                let allowed = super::build::integer_range(&path).map(|r| r.describe());
                return Err(ScenarioError {
                    location: Location::Override {
                        raw: raw.to_string(),
                    },
                    key: path_string(&path),
                    // past TOML's integers: no value a scenario can hold
                    value: None,
                    message: format!(
                        "value {v} is out of range; allowed: {}",
                        allowed.unwrap_or_default()
                    ),
                });
            }
            Err(_) => Value::String(v.to_string()),
        };
        Ok(Override {
            raw: raw.to_string(),
            path,
            value,
        })
    }

    #[allow(clippy::result_large_err)]
    fn apply(&self, root: &mut toml::Table) -> Result<(), ScenarioError> {
        let mut tree = Value::Table(std::mem::take(root));
        let result = set_path(&mut tree, &self.path, &self.value);
        if let Value::Table(t) = tree {
            *root = t;
        }
        result.map_err(|message| ScenarioError {
            location: Location::Override {
                raw: self.raw.clone(),
            },
            key: path_string(&self.path),
            value: Some(self.value.clone()),
            message,
        })
    }
}

/// True for the TOML parser's message on an integer that does not fit
/// its 64-bit signed integers.
fn too_large(message: &str) -> bool {
    message.contains("too large") || message.contains("overflow")
}

/// Sets `value` at `path` below `cur`, creating tables on the way; a key
/// segment on a list selects the element whose `name` is that key.
fn set_path(cur: &mut Value, path: &[Seg], value: &Value) -> Result<(), String> {
    set_below(cur, &[], path, value)
}

/// [`set_path`] at `done`, the part of the key already followed.
fn set_below(cur: &mut Value, done: &[Seg], path: &[Seg], value: &Value) -> Result<(), String> {
    let Some((seg, rest)) = path.split_first() else {
        *cur = value.clone();
        return Ok(());
    };
    let here = [done, std::slice::from_ref(seg)].concat();
    match (seg, cur) {
        (Seg::Key(key), Value::Table(t)) => {
            let next = t
                .entry(key.clone())
                .or_insert_with(|| Value::Table(toml::Table::new()));
            set_below(next, &here, rest, value)
        }
        (Seg::Key(key), Value::Array(a)) => {
            let name = |e: &Value| e.get("name").and_then(Value::as_str).map(str::to_owned);
            let Some(k) = a
                .iter()
                .position(|e| name(e).as_deref() == Some(key.as_str()))
            else {
                let names: Vec<String> = a.iter().filter_map(name).collect();
                let names: Vec<&str> = names.iter().map(String::as_str).collect();
                return Err(format!(
                    "no element named `{key}` in this list{}",
                    did_you_mean(key, &names)
                ));
            };
            set_below(&mut a[k], &here, rest, value)
        }
        (Seg::Index(i), Value::Array(a)) => {
            let len = a.len();
            let e = a.get_mut(*i).ok_or_else(|| {
                format!("index {i} is out of range: the list has {len} element(s)")
            })?;
            set_below(e, &here, rest, value)
        }
        (Seg::Index(i), Value::Table(t)) if t.is_empty() => Err(format!(
            "`{}` is not given in the scenario, so it has no element [{i}]; set the whole list instead, as in {}=[...]",
            path_string(done),
            path_string(done)
        )),
        (Seg::Index(i), Value::Table(_)) => Err(format!(
            "`{}` is a table, not a list: it has no element [{i}]; select its keys by name",
            path_string(done)
        )),
        (_, v) => Err(format!(
            "`{}` is a single value ({v}), not a table or list: nothing is below it",
            path_string(done)
        )),
    }
}

/// Converts a byte offset into 1-based line and column.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let offset = offset.min(text.len());
    let before = &text[..offset];
    let line = before.matches('\n').count() + 1;
    let col = before.rfind('\n').map_or(offset, |p| offset - p - 1) + 1;
    (line, col)
}

/// Byte span of the value at `path` in a TOML text (or of the nearest
/// enclosing table that exists).
/// With `key`, the span of the last key itself rather than its value.
pub fn find_span(text: &str, path: &[Seg], key: bool) -> Option<std::ops::Range<usize>> {
    use toml::de::{DeTable, DeValue};
    let doc = DeTable::parse(text).ok()?;
    let mut span = None;
    let mut table = Some(doc.get_ref());
    let mut array: Option<&toml::de::DeArray> = None;
    for (depth, seg) in path.iter().enumerate() {
        let next = match (seg, table, array) {
            (Seg::Key(k), Some(t), _) => t
                .iter()
                .find(|(name, _)| name.get_ref() == k)
                .map(|(name, v)| (Some(name.span()), v)),
            (Seg::Index(i), _, Some(a)) => a.get(*i).map(|v| (None, v)),
            _ => None,
        };
        let Some((name_span, v)) = next else { break };
        span = match name_span {
            Some(ns) if key && depth + 1 == path.len() => Some(ns),
            _ => Some(v.span()),
        };
        table = None;
        array = None;
        match v.get_ref() {
            DeValue::Table(t) => table = Some(t),
            DeValue::Array(a) => array = Some(a),
            _ => {}
        }
    }
    span
}

/// Where a key's value is: its line and column in the file `name` (or the
/// nearest enclosing table's), or the `--set` that set it.
pub fn locate(name: &str, text: &str, overrides: &[Override], path: &[Seg]) -> Location {
    locate_at(name, text, overrides, path, false)
}

fn locate_at(name: &str, text: &str, overrides: &[Override], path: &[Seg], key: bool) -> Location {
    if let Some(o) = overrides
        .iter()
        .rev()
        .find(|o| path.starts_with(&o.path) || o.path.starts_with(path))
    {
        return Location::Override { raw: o.raw.clone() };
    }
    match find_span(text, path, key) {
        Some(sp) => at_offset(name, text, sp.start),
        None => Location::file(name),
    }
}

/// The file location of byte `offset` of `text`.
fn at_offset(name: &str, text: &str, offset: usize) -> Location {
    let (l, c) = line_col(text, offset);
    Location::File {
        file: name.to_string(),
        line: Some(l),
        column: Some(c),
    }
}

/// The error `message` about the key at `path` of the scenario `name`
/// (`text` with `overrides`, giving the table `resolved`).
pub fn error_at(
    name: &str,
    text: &str,
    overrides: &[Override],
    resolved: &toml::Table,
    path: &[Seg],
    message: String,
) -> ScenarioError {
    ScenarioError {
        location: locate(name, text, overrides, path),
        key: path_string(path),
        value: table_value(resolved, path),
        message,
    }
}

/// Edit distance, for "did you mean" suggestions.
fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut row: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut prev = row[0];
        row[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let cur = row[j + 1];
            row[j + 1] = (prev + usize::from(ca != *cb))
                .min(row[j] + 1)
                .min(row[j + 1] + 1);
            prev = cur;
        }
    }
    row[b.len()]
}

/// The closest of `options` to `word`, if reasonably close: one that
/// differs only in case, else the nearest in edit distance that keeps at
/// least one of its characters.
pub fn suggest<'a>(word: &str, options: &[&'a str]) -> Option<&'a str> {
    if let Some(o) = options.iter().find(|o| o.eq_ignore_ascii_case(word)) {
        return Some(o);
    }
    options
        .iter()
        .map(|o| (levenshtein(word, o), *o))
        .filter(|(d, o)| *d <= 2.max(o.len() / 3) && *d < o.chars().count())
        .min()
        .map(|(_, o)| o)
}

/// ` (did you mean `x`?)` for the closest of `options` to `word`, or nothing.
pub fn did_you_mean(word: &str, options: &[&str]) -> String {
    suggest(word, options).map_or(String::new(), |s| format!(" (did you mean `{s}`?)"))
}

/// Parses text plus overrides into a [`Scenario`] (no range checks yet).
pub fn parse(
    name: &str,
    text: &str,
    overrides: &[Override],
) -> Result<(Scenario, toml::Table), ScenarioErrors> {
    let one = |e: ScenarioError| ScenarioErrors(vec![e]);
    let mut table: toml::Table = toml::from_str(text).map_err(|e| {
        let location = match e.span() {
            Some(sp) => at_offset(name, text, sp.start),
            None => Location::file(name),
        };
        let mut message = format!("invalid TOML: {}", e.message().trim_end());
        if too_large(e.message()) {
            message += &format!("; TOML integers are at most {} (2^63 - 1)", i64::MAX);
        }
        one(ScenarioError {
            location,
            key: String::new(),
            value: None,
            message,
        })
    })?;
    for o in overrides {
        o.apply(&mut table).map_err(one)?;
    }
    let resolved = table.clone();
    let scenario: Scenario =
        serde_path_to_error::deserialize(Value::Table(table)).map_err(|e| {
            let mut path: Vec<Seg> = e
                .path()
                .iter()
                .filter_map(|s| match s {
                    serde_path_to_error::Segment::Seq { index } => Some(Seg::Index(*index)),
                    serde_path_to_error::Segment::Map { key } => Some(Seg::Key(key.clone())),
                    _ => None,
                })
                .collect();
            let inner = e.into_inner();
            let original = inner.message().to_string();
            let mut message = original.clone();
            let mut at_key = false;
            if let Some(rest) = original.strip_prefix("unknown field `")
                && let Some((field, expected)) = rest.split_once('`')
            {
                let options: Vec<&str> = expected.split('`').skip(1).step_by(2).collect();
                if path.last() != Some(&Seg::Key(field.to_string())) {
                    path.push(Seg::Key(field.to_string()));
                }
                at_key = true;
                message = format!(
                    "unknown key; allowed keys here: {}{}",
                    options.join(", "),
                    did_you_mean(field, &options)
                );
            }
            let whole = super::build::integer_range(&path)
                .map_or("a whole number".to_string(), |r| r.describe());
            message = message
                .replace("expected f64", "expected a number")
                .replace("expected u64", &format!("expected {whole}"));
            if message.starts_with("missing field `") {
                message = format!("{message} (this table needs it)");
            }
            one(ScenarioError {
                location: locate_at(name, text, overrides, &path, at_key),
                key: path_string(&path),
                value: table_value(&resolved, &path),
                message,
            })
        })?;
    Ok((scenario, resolved))
}
