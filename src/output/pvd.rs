//! ParaView collection index (`.pvd`): one `DataSet` per frame with its
//! time, so ParaView shows a time series. Rewritten whole (atomically) on
//! every addition, so it is valid at every moment of a run.

use super::atomic::write_atomic;
use std::io;
use std::path::{Path, PathBuf};

/// A `.pvd` file and the frames listed in it.
#[derive(Clone, Debug)]
pub struct Pvd {
    path: PathBuf,
    entries: Vec<(f64, String)>,
}

impl Pvd {
    /// An empty index to be written at `path`; nothing is written yet.
    pub fn new(path: &Path) -> Self {
        Pvd {
            path: path.to_path_buf(),
            entries: Vec::new(),
        }
    }

    /// The index file's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `(time in s, file relative to the .pvd)` of every entry, in order.
    pub fn entries(&self) -> &[(f64, String)] {
        &self.entries
    }

    /// Adds a frame at `time` (s) and rewrites the file. The entry is kept
    /// even if the write fails, so a later successful write lists it.
    pub fn add(&mut self, time: f64, file: &str) -> io::Result<()> {
        self.entries.push((time, file.to_string()));
        self.write()
    }

    /// Adds an entry without writing the file.
    pub fn push(&mut self, time: f64, file: &str) {
        self.entries.push((time, file.to_string()));
    }

    /// Writes the index as it stands.
    pub fn write(&self) -> io::Result<()> {
        write_atomic(&self.path, self.render().as_bytes())
    }

    /// The XML text of the index.
    pub fn render(&self) -> String {
        let mut s = String::from(
            "<?xml version=\"1.0\"?>\n\
             <VTKFile type=\"Collection\" version=\"0.1\" byte_order=\"LittleEndian\">\n  \
             <Collection>\n",
        );
        for (t, file) in &self.entries {
            s.push_str(&format!(
                "    <DataSet timestep=\"{t}\" group=\"\" part=\"0\" file=\"{}\"/>\n",
                escape(file)
            ));
        }
        s.push_str("  </Collection>\n</VTKFile>\n");
        s
    }
}

/// Escapes text for an XML attribute value.
fn escape(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::test_dir;

    #[test]
    fn rewritten_with_every_entry() {
        let path = test_dir("pvd").join("particles.pvd");
        let mut pvd = Pvd::new(&path);
        pvd.add(0.0, "frames/particles_000000.vtu").unwrap();
        pvd.add(1.5e-5, "frames/particles_000001.vtu").unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let sets: Vec<&str> = text.lines().filter(|l| l.contains("<DataSet")).collect();
        assert_eq!(sets.len(), 2);
        assert!(sets[1].contains("timestep=\"0.000015\""));
        assert!(sets[1].contains("file=\"frames/particles_000001.vtu\""));
        assert_eq!("0.000015".parse::<f64>().unwrap(), 1.5e-5);
        assert!(text.ends_with("</VTKFile>\n"));
    }

    #[test]
    fn escapes_attribute_text() {
        assert_eq!(escape("a&b\"<c>"), "a&amp;b&quot;&lt;c&gt;");
    }
}
