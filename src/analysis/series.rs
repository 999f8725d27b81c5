//! Reading `series.csv` back (see [`crate::output::series`]).

use super::AnalysisError;
use std::path::Path;

/// The columns of a `series.csv`.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Table {
    /// Column names, in file order.
    pub names: Vec<String>,
    /// One vector per column, all of the same length.
    pub columns: Vec<Vec<f64>>,
}

impl Table {
    /// Parses CSV text with a header line; every cell must be a number.
    pub fn parse(text: &str) -> Result<Self, AnalysisError> {
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .ok_or_else(|| AnalysisError::format("empty series"))?;
        let names: Vec<String> = header.split(',').map(|s| s.trim().to_string()).collect();
        let mut columns = vec![Vec::new(); names.len()];
        for (k, line) in lines.enumerate() {
            let cells: Vec<&str> = line.split(',').collect();
            if cells.len() != names.len() {
                return Err(AnalysisError::Format(format!(
                    "row {}: {} cells, the header has {}",
                    k + 1,
                    cells.len(),
                    names.len()
                )));
            }
            for (col, cell) in columns.iter_mut().zip(cells) {
                col.push(cell.trim().parse::<f64>().map_err(|_| {
                    AnalysisError::Format(format!("row {}: `{cell}` is not a number", k + 1))
                })?);
            }
        }
        Ok(Table { names, columns })
    }

    /// Reads `path`.
    pub fn read(path: &Path) -> Result<Self, AnalysisError> {
        let text = crate::files::read_text(path, crate::files::TABLE_CAP).map_err(|source| {
            AnalysisError::Io {
                action: "read",
                path: path.to_path_buf(),
                source,
            }
        })?;
        Self::parse(&text).map_err(|e| e.in_file(path))
    }

    /// The column called `name`.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|k| self.columns[k].as_slice())
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_columns_and_rejects_ragged_rows() {
        let t = Table::parse("time,ke_total\n0,1.5\n0.01,2\n").unwrap();
        assert_eq!(t.rows(), 2);
        assert_eq!(t.column("ke_total"), Some(&[1.5, 2.0][..]));
        assert!(t.column("nope").is_none());
        assert!(Table::parse("a,b\n1\n").is_err());
        assert!(Table::parse("a\nx\n").is_err());
    }
}
