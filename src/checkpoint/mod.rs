//! Checkpoints: the complete state of a run, written atomically, verified
//! on reading, and used by `scree resume` to continue bit-identically.
//!
//! File layout (little-endian), see docs/checkpoints.md:
//!
//! ```text
//! 0   8  magic "SCREECKP"
//! 8   4  format version (u32)
//! 12  4  CRC32 of bytes 16.. (meta_len, body_len, meta, body)
//! 16  4  meta_len (u32)
//! 20  8  body_len (u64)
//! 28     meta  (postcard: Meta)
//!        body  (postcard: Body)
//! ```
//!
//! The meta block is small and read first, so a checkpoint from another
//! scree version or scenario is named as such even if its body layout
//! differs. Every length and count is checked against the file size before
//! anything is allocated from it, and the body is decoded only after its
//! checksum matched.

use crate::contact::History;
use crate::flow::FlowState;
use crate::neighbor::MeshHistory;
use crate::sim::{LastEvaluation, Simulation};
use crate::state::Particles;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::io::{self, Write};
use std::path::Path;

mod files;
pub use files::{dir_of, file_name, list, write_rotating};

/// The file's first bytes.
pub const MAGIC: &[u8; 8] = b"SCREECKP";
/// Version of the layout above and of [`Meta`] / [`Body`].
pub const FORMAT_VERSION: u32 = 5;
/// Bytes before the meta block.
pub const PREFIX: usize = 28;
/// Largest meta block accepted (bytes).
const MAX_META: u32 = 1 << 16;
/// Smallest encoding of one particle in the body (bytes): 5 vectors, 3 floats, 2 varints.
const MIN_PARTICLE_BYTES: u64 = 5 * 24 + 3 * 8 + 2;
/// Smallest encoding of one keyed history: 4 vectors, 4 floats, a bool, a varint key.
const MIN_HISTORY_BYTES: u64 = 4 * 24 + 4 * 8 + 2;

/// What identifies a checkpoint, readable without decoding the body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Meta {
    /// scree's version that wrote it.
    pub scree_version: String,
    /// FNV-1a 64 of the resolved scenario text ([`scenario_hash`]).
    pub scenario_hash: u64,
    /// Steps taken.
    pub step: u64,
    /// Simulated time (s).
    pub time: f64,
    /// Particles held.
    pub particles: u64,
    /// Started particle-pair contact histories held.
    pub pair_histories: u64,
    /// Started wall-contact histories held.
    pub wall_histories: u64,
    /// Started mesh-contact histories held.
    pub mesh_histories: u64,
}

/// What the output files held when the checkpoint was taken.
pub use crate::output::OutputState;

/// The complete state.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Body {
    /// Particles in storage order, every field.
    pub particles: Particles,
    /// Started particle-pair histories by pair key, sorted by key.
    pub pair_hist: Vec<(u64, History)>,
    /// Started wall-contact histories by wall key, sorted by key.
    pub wall_hist: Vec<(u64, History)>,
    /// Started mesh-contact histories by key and slot, sorted.
    pub mesh_hist: Vec<MeshHistory>,
    /// The digest of each wall's mesh (0 for an analytic wall), in wall
    /// order: a run resumes only on the meshes it started with.
    pub mesh_digests: Vec<u32>,
    /// Observables of the last force evaluation.
    pub last: LastEvaluation,
    /// The inflows' state and the ledger of what entered and left.
    pub flow: FlowState,
    /// What the output files held when the checkpoint was taken.
    pub outputs: OutputState,
    /// The resolved scenario (TOML) the run was started with.
    pub scenario: String,
}

/// [`Body`] by reference: the same encoding, without copying the particles.
#[derive(Serialize)]
struct BodyRef<'a> {
    particles: &'a Particles,
    pair_hist: &'a [(u64, History)],
    wall_hist: &'a [(u64, History)],
    mesh_hist: &'a [MeshHistory],
    mesh_digests: &'a [u32],
    last: &'a LastEvaluation,
    flow: &'a FlowState,
    outputs: &'a OutputState,
    scenario: &'a str,
}

impl<'a> BodyRef<'a> {
    fn of(b: &'a Body) -> Self {
        BodyRef {
            particles: &b.particles,
            pair_hist: &b.pair_hist,
            wall_hist: &b.wall_hist,
            mesh_hist: &b.mesh_hist,
            mesh_digests: &b.mesh_digests,
            last: &b.last,
            flow: &b.flow,
            outputs: &b.outputs,
            scenario: &b.scenario,
        }
    }
}

/// A simulation's state ready to be written, borrowing the particle arrays
/// (a 2M-particle run must not hold a second copy of them to checkpoint).
pub struct Snapshot<'a> {
    /// The header written before the body.
    pub meta: Meta,
    particles: &'a Particles,
    pair_hist: Vec<(u64, History)>,
    wall_hist: Vec<(u64, History)>,
    mesh_hist: Vec<MeshHistory>,
    mesh_digests: Vec<u32>,
    last: LastEvaluation,
    flow: FlowState,
    outputs: OutputState,
    scenario: &'a str,
}

impl<'a> Snapshot<'a> {
    /// Captures the simulation's state (no force evaluation, nothing changes).
    pub fn of(sim: &'a Simulation, outputs: OutputState, scenario: &'a str) -> Self {
        let h = sim.state.nl.histories();
        let (pair_hist, wall_hist, mesh_hist) = (h.pairs, h.walls, h.meshes);
        Snapshot {
            meta: Meta {
                scree_version: env!("CARGO_PKG_VERSION").to_string(),
                scenario_hash: scenario_hash(scenario),
                step: sim.state.step,
                time: sim.time(),
                particles: sim.state.particles.len() as u64,
                pair_histories: pair_hist.len() as u64,
                wall_histories: wall_hist.len() as u64,
                mesh_histories: mesh_hist.len() as u64,
            },
            particles: &sim.state.particles,
            pair_hist,
            wall_hist,
            mesh_hist,
            mesh_digests: mesh_digests(&sim.state.walls),
            last: sim.last.clone(),
            flow: sim.state.flow.state(),
            outputs,
            scenario,
        }
    }

    fn body(&self) -> BodyRef<'_> {
        BodyRef {
            particles: self.particles,
            pair_hist: &self.pair_hist,
            wall_hist: &self.wall_hist,
            mesh_hist: &self.mesh_hist,
            mesh_digests: &self.mesh_digests,
            last: &self.last,
            flow: &self.flow,
            outputs: &self.outputs,
            scenario: self.scenario,
        }
    }

    /// Writes the file's bytes to `w`.
    pub fn write_to<W: Write>(&self, w: W) -> io::Result<W> {
        encode_to(&self.meta, &self.body(), w)
    }

    /// Writes the checkpoint to `path` atomically (temp file, fsync, rename).
    pub fn save(&self, path: &Path) -> io::Result<()> {
        let f = crate::output::atomic::AtomicFile::create(path)?;
        self.write_to(f)?.commit()
    }
}

/// A writer that keeps the first I/O error (postcard reports only that the
/// write failed) and, when it only counts, the CRC and length of the bytes.
struct Sink<W> {
    inner: Option<W>,
    crc: crc32fast::Hasher,
    len: u64,
    err: Option<io::Error>,
}

impl<W: Write> Write for Sink<W> {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.write_all(buf)?;
        Ok(buf.len())
    }

    fn write_all(&mut self, buf: &[u8]) -> io::Result<()> {
        match &mut self.inner {
            Some(w) => w.write_all(buf).map_err(|e| {
                let copy = io::Error::new(e.kind(), e.to_string());
                self.err.get_or_insert(e);
                copy
            }),
            None => {
                self.crc.update(buf);
                self.len += buf.len() as u64;
                Ok(())
            }
        }
    }

    fn flush(&mut self) -> io::Result<()> {
        let Some(w) = &mut self.inner else {
            return Ok(());
        };
        w.flush().map_err(|e| {
            let copy = io::Error::new(e.kind(), e.to_string());
            self.err.get_or_insert(e);
            copy
        })
    }
}

/// Streams the layout of the module docs: the body is serialised twice,
/// once to learn its checksum and length, once into `w`, so nothing the
/// size of the state is buffered.
fn encode_to<W: Write>(meta: &Meta, body: &BodyRef<'_>, mut w: W) -> io::Result<W> {
    let postcard_err = |e: postcard::Error| io::Error::other(format!("encoding: {e}"));
    let meta_bytes = postcard::to_allocvec(meta).map_err(postcard_err)?;
    let counting = Sink::<io::Sink> {
        inner: None,
        crc: crc32fast::Hasher::new(),
        len: 0,
        err: None,
    };
    let counted = postcard::to_io(body, io::BufWriter::with_capacity(1 << 16, counting))
        .map_err(postcard_err)?
        .into_inner()
        .map_err(|e| e.into_error())?;
    let mut crc = crc32fast::Hasher::new();
    crc.update(&(meta_bytes.len() as u32).to_le_bytes());
    crc.update(&counted.len.to_le_bytes());
    crc.update(&meta_bytes);
    crc.combine(&counted.crc);
    w.write_all(MAGIC)?;
    w.write_all(&FORMAT_VERSION.to_le_bytes())?;
    w.write_all(&crc.finalize().to_le_bytes())?;
    w.write_all(&(meta_bytes.len() as u32).to_le_bytes())?;
    w.write_all(&counted.len.to_le_bytes())?;
    w.write_all(&meta_bytes)?;
    let mut sink = Sink {
        inner: Some(w),
        crc: crc32fast::Hasher::new(),
        len: 0,
        err: None,
    };
    match postcard::to_io(body, &mut sink) {
        Ok(_) => Ok(sink.inner.expect("a writer")),
        Err(e) => Err(sink.err.unwrap_or_else(|| postcard_err(e))),
    }
}

/// A decoded checkpoint.
#[derive(Clone, Debug, PartialEq)]
pub struct Checkpoint {
    /// The header: versions, scenario hash, step, time, counts.
    pub meta: Meta,
    /// The complete state.
    pub body: Body,
}

/// Why a checkpoint cannot be used.
#[derive(Clone, Debug, PartialEq)]
pub enum CheckpointError {
    /// Not a checkpoint, truncated, or its checksum does not match.
    Damaged(String),
    /// Written by another format version.
    Format {
        /// The format version the file holds.
        found: u32,
    },
    /// Written by another scree version.
    Version {
        /// The scree version that wrote the file.
        found: String,
    },
    /// Written for another scenario; the keys that differ.
    Scenario {
        /// The keys whose values differ.
        differences: Vec<String>,
    },
    /// Reading or writing the file failed; the system's message.
    Io(String),
}

impl fmt::Display for CheckpointError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            CheckpointError::Damaged(m) => write!(f, "damaged: {m}"),
            CheckpointError::Format { found } => write!(
                f,
                "checkpoint format version {found}; this scree reads version {FORMAT_VERSION}"
            ),
            CheckpointError::Version { found } => write!(
                f,
                "written by scree {found}; this is scree {} (a resume must use the same version to be exact)",
                env!("CARGO_PKG_VERSION")
            ),
            CheckpointError::Scenario { differences } => write!(
                f,
                "written for a different scenario; differing keys: {}",
                differences.join("; ")
            ),
            CheckpointError::Io(m) => write!(f, "{m}"),
        }
    }
}

/// The digest of each wall's mesh, 0 for an analytic wall.
pub fn mesh_digests(walls: &crate::walls::WallSet) -> Vec<u32> {
    walls
        .walls
        .iter()
        .map(|w| w.mesh.as_ref().map_or(0, |m| m.digest))
        .collect()
}

/// FNV-1a 64-bit hash of a scenario text.
pub fn scenario_hash(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.as_bytes() {
        h ^= *b as u64;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

impl Checkpoint {
    /// Captures the simulation's state as an owned copy (see [`Snapshot`]
    /// for writing without one).
    pub fn capture(sim: &Simulation, outputs: OutputState, scenario: &str) -> Self {
        let snap = Snapshot::of(sim, outputs, scenario);
        Checkpoint {
            meta: snap.meta,
            body: Body {
                particles: snap.particles.clone(),
                pair_hist: snap.pair_hist,
                wall_hist: snap.wall_hist,
                mesh_hist: snap.mesh_hist,
                mesh_digests: snap.mesh_digests,
                last: snap.last,
                flow: snap.flow,
                outputs: snap.outputs,
                scenario: scenario.to_string(),
            },
        }
    }

    /// The file's bytes.
    pub fn encode(&self) -> Vec<u8> {
        encode_to(&self.meta, &BodyRef::of(&self.body), Vec::new()).expect("a Vec takes any write")
    }

    /// Decodes and verifies a checkpoint: magic, format version, lengths,
    /// checksum, counts against the payload size, then the decoded arrays'
    /// consistency. Never panics; allocates at most about `bytes.len()`.
    pub fn decode(bytes: &[u8]) -> Result<Self, CheckpointError> {
        let damaged = |m: &str| Err(CheckpointError::Damaged(m.to_string()));
        if bytes.len() < PREFIX {
            return damaged(&format!(
                "{} bytes, shorter than the {PREFIX}-byte header (truncated?)",
                bytes.len()
            ));
        }
        if &bytes[..8] != MAGIC {
            return damaged("not a scree checkpoint (wrong magic bytes)");
        }
        let u32_at = |o: usize| u32::from_le_bytes(bytes[o..o + 4].try_into().expect("4 bytes"));
        let format = u32_at(8);
        if format != FORMAT_VERSION {
            return Err(CheckpointError::Format { found: format });
        }
        let crc = u32_at(12);
        let meta_len = u32_at(16);
        let body_len = u64::from_le_bytes(bytes[20..28].try_into().expect("8 bytes"));
        if meta_len > MAX_META {
            return damaged(&format!("meta block of {meta_len} bytes is implausible"));
        }
        let expected = (PREFIX as u64)
            .checked_add(meta_len as u64)
            .and_then(|n| n.checked_add(body_len));
        if expected != Some(bytes.len() as u64) {
            return damaged(&format!(
                "the header announces {} bytes, the file has {} (truncated or appended to)",
                expected.map_or("too many".to_string(), |n| n.to_string()),
                bytes.len()
            ));
        }
        let actual = crc32fast::hash(&bytes[16..]);
        if actual != crc {
            return damaged(&format!(
                "checksum mismatch (stored {crc:08x}, computed {actual:08x})"
            ));
        }
        let meta_bytes = &bytes[PREFIX..PREFIX + meta_len as usize];
        let body_bytes = &bytes[PREFIX + meta_len as usize..];
        let meta: Meta = postcard::from_bytes(meta_bytes)
            .map_err(|e| CheckpointError::Damaged(format!("meta block: {e}")))?;
        if meta.scree_version != env!("CARGO_PKG_VERSION") {
            return Err(CheckpointError::Version {
                found: meta.scree_version,
            });
        }
        let need = meta
            .particles
            .checked_mul(MIN_PARTICLE_BYTES)
            .and_then(|a| {
                meta.pair_histories
                    .checked_add(meta.wall_histories)?
                    .checked_add(meta.mesh_histories)?
                    .checked_mul(MIN_HISTORY_BYTES)?
                    .checked_add(a)
            });
        if need.is_none_or(|n| n > body_len) {
            return damaged(&format!(
                "{} particles and {} histories cannot fit in {body_len} bytes",
                meta.particles,
                meta.pair_histories
                    .saturating_add(meta.wall_histories)
                    .saturating_add(meta.mesh_histories)
            ));
        }
        let body: Body = postcard::from_bytes(body_bytes)
            .map_err(|e| CheckpointError::Damaged(format!("body: {e}")))?;
        let p = &body.particles;
        let n = p.id.len();
        let lens = [
            p.x.len(),
            p.v.len(),
            p.w.len(),
            p.f.len(),
            p.t.len(),
            p.radius.len(),
            p.mass.len(),
            p.inertia.len(),
            p.coordination.len(),
            p.material.len(),
        ];
        if n as u64 != meta.particles || lens.iter().any(|&l| l != n) {
            return damaged("particle arrays of different lengths");
        }
        if body.pair_hist.len() as u64 != meta.pair_histories
            || body.wall_hist.len() as u64 != meta.wall_histories
            || body.mesh_hist.len() as u64 != meta.mesh_histories
            || body.last.wall_force.len() != body.last.wall_torque.len()
            || body.last.wall_force.len() != body.last.wall_torque_model.len()
        {
            return damaged("history or wall counts disagree with the header");
        }
        Ok(Checkpoint { meta, body })
    }

    /// Reads and verifies `path`: a regular file, read only as far as its
    /// header announces once its size is that.
    pub fn read(path: &Path) -> Result<Self, CheckpointError> {
        use std::io::Read;
        let io = |e: io::Error| CheckpointError::Io(format!("cannot read {}: {e}", path.display()));
        let (file, len) = crate::files::open(path).map_err(io)?;
        let mut bytes = Vec::new();
        let mut file = file.take(PREFIX as u64);
        file.read_to_end(&mut bytes).map_err(io)?;
        // anything else is named by `decode` from the prefix alone
        if bytes.len() == PREFIX
            && &bytes[..8] == MAGIC
            && bytes[8..12] == FORMAT_VERSION.to_le_bytes()
        {
            let meta_len = u32::from_le_bytes(bytes[16..20].try_into().expect("4 bytes"));
            let body_len = u64::from_le_bytes(bytes[20..28].try_into().expect("8 bytes"));
            let expected = (PREFIX as u64)
                .checked_add(meta_len as u64)
                .and_then(|n| n.checked_add(body_len));
            if expected != Some(len) {
                return Err(CheckpointError::Damaged(format!(
                    "the header announces {} bytes, the file has {len} (truncated or appended to)",
                    expected.map_or("too many".to_string(), |n| n.to_string()),
                )));
            }
            let mut file = file.into_inner().take(len - PREFIX as u64);
            bytes.reserve_exact((len - PREFIX as u64) as usize);
            file.read_to_end(&mut bytes).map_err(io)?;
        }
        Self::decode(&bytes)
    }

    /// Refuses a checkpoint taken for another scenario, naming the keys that differ.
    ///
    /// The two are compared as TOML values, so formatting and comments do
    /// not count, and without the mesh walls' `file` paths: a mesh file
    /// may have moved, and the checkpoint's CRC32 of each mesh
    /// ([`mesh_digests`]) tells whether the file found holds the same
    /// triangles.
    pub fn check_scenario(&self, scenario: &str) -> Result<(), CheckpointError> {
        if self.meta.scenario_hash == scenario_hash(scenario) && self.body.scenario == scenario {
            return Ok(());
        }
        let parse = |text: &str| {
            let Ok(mut t) = toml::from_str::<toml::Table>(text) else {
                // unreadable: compared as text, never as an empty table
                return toml::Value::String(format!("(not TOML) {text}"));
            };
            let walls = t.get_mut("walls").and_then(|w| w.as_array_mut());
            for w in walls.into_iter().flatten() {
                if let Some(w) = w.as_table_mut() {
                    w.remove("file");
                }
            }
            toml::Value::Table(t)
        };
        let mut differences = Vec::new();
        diff(
            "",
            &parse(&self.body.scenario),
            &parse(scenario),
            &mut differences,
        );
        if differences.is_empty() {
            return Ok(());
        }
        Err(CheckpointError::Scenario { differences })
    }
}

/// Key-level differences between two TOML values: `key: checkpoint A, now B`.
fn diff(path: &str, a: &toml::Value, b: &toml::Value, out: &mut Vec<String>) {
    use toml::Value;
    let sub = |k: &str| {
        if path.is_empty() {
            k.to_string()
        } else {
            format!("{path}.{k}")
        }
    };
    match (a, b) {
        (Value::Table(ta), Value::Table(tb)) => {
            for (k, va) in ta {
                match tb.get(k) {
                    Some(vb) => diff(&sub(k), va, vb, out),
                    None => out.push(format!("{}: checkpoint {va}, now absent", sub(k))),
                }
            }
            for (k, vb) in tb {
                if !ta.contains_key(k) {
                    out.push(format!("{}: checkpoint absent, now {vb}", sub(k)));
                }
            }
        }
        (Value::Array(xa), Value::Array(xb)) if xa.len() == xb.len() => {
            for (i, (va, vb)) in xa.iter().zip(xb).enumerate() {
                diff(&format!("{path}[{i}]"), va, vb, out);
            }
        }
        _ if a != b => out.push(format!("{path}: checkpoint {a}, now {b}")),
        _ => {}
    }
}

#[cfg(test)]
mod tests;
