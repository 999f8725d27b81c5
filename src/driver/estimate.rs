//! What a run will need, from its scenario alone, before a particle is
//! placed: the particle count, the peak memory, the disk space of its
//! outputs; and what this machine has (available memory, free space where
//! the outputs go), so that `scree check` and `scree run` can say so and
//! a run that cannot fit is refused before it allocates or writes.

use crate::flow::Rate;
use crate::insert::{RadiusDist, Target};
use crate::output::vtu;
use crate::scenario::Loaded;
use crate::walls::WallSet;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::path::Path;

/// Memory a run holds before its particles (binary, thread stacks,
/// buffers), bytes: the drum bench's peak RSS less its particles'.
pub const BASE_MEMORY: u64 = 8 << 20;

/// Peak memory per particle of a packed bed, bytes: the particle arrays
/// and scratch (about 400), about 3.6 listed pairs (12 bytes each, and
/// their sorting at a build) and 1.5 contacts (184-byte store slots) per
/// particle, with the store's slack. Calibrated on the drum and the long
/// drum (docs/checkpoints.md, "Resources").
pub const MEMORY_PER_PARTICLE: u64 = 1100;

/// Memory per particle of a bed as placed, before it touches (bytes):
/// the particle arrays and scratch, and per listed pair its 12 bytes and
/// their sorting at a build.
const LOOSE_PER_PARTICLE: f64 = 400.0;
const PER_LISTED_PAIR: f64 = 24.0;

/// Listed pairs per particle of a random placement at solid fraction
/// `phi` with skin `s` over radius `r`: half the partners whose centre
/// lies in the shell from 2r to 2r + s, `phi ((2 + s/r)^3 - 8) / 2`, times
/// the contact shell's excess of a random sequential placement over an
/// ideal gas (1.5: the 2M box bench lists 1.44 per particle at phi = 0.25,
/// s/r = 0.5).
fn listed_pairs(phi: f64, s_over_r: f64) -> f64 {
    1.5 * 0.5 * phi * ((2.0 + s_over_r).powi(3) - 8.0)
}

/// Bytes of one particle in a checkpoint (five vectors, three numbers,
/// two integers) and of one saved contact history (with its key), and
/// contacts per particle assumed for it.
const CHECKPOINT_PER_PARTICLE: u64 = 146;
const CHECKPOINT_PER_CONTACT: u64 = 141;
const CONTACTS_PER_PARTICLE: f64 = 2.0;

/// Bytes of one `series.csv` number, with its comma.
const SERIES_PER_COLUMN: u64 = 16;

/// What a scenario's run needs (bytes, counts).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Estimate {
    /// Particles per group, the most each inflow adds during the run, and
    /// in all (outflows aside).
    pub per_group: Vec<u64>,
    /// The most particles each inflow adds during the run.
    pub per_inflow: Vec<u64>,
    /// Particles in all (outflows aside).
    pub particles: u64,
    /// Time steps of the run.
    pub steps: u64,
    /// Particle-steps of the run: each group's particles for every step,
    /// each inflow's for the steps after they come in (fed at its rate
    /// from its start until its mass or stop), outflows aside.
    pub particle_steps: f64,
    /// Peak memory (bytes) once the bed is packed, which refusals use, and
    /// while the particles are still as placed (inflows' counted packed).
    pub memory: u64,
    /// Peak memory (bytes) while the particles are still as placed.
    pub memory_placed: u64,
    /// Frames written, and the bytes of the outputs: frames (particles and
    /// walls), `series.csv`, the checkpoints kept.
    pub frames: u64,
    /// Bytes of the particle and wall frames.
    pub disk_frames: u64,
    /// Bytes of `series.csv`.
    pub disk_series: u64,
    /// Bytes of the checkpoints kept.
    pub disk_checkpoints: u64,
}

impl Estimate {
    /// The bytes of all outputs (saturating at `u64::MAX`).
    pub fn disk(&self) -> u64 {
        self.disk_frames
            .saturating_add(self.disk_series)
            .saturating_add(self.disk_checkpoints)
    }
}

/// Mean mass (kg) of a particle of `radius` and `density`, from 4,096 draws.
fn mean_mass(radius: &RadiusDist, density: f64) -> f64 {
    let mut rng = ChaCha8Rng::seed_from_u64(1);
    let draws = 4096;
    let r3: f64 = (0..draws)
        .map(|_| radius.sample(&mut rng).powi(3))
        .sum::<f64>()
        / draws as f64;
    density * 4.0 / 3.0 * std::f64::consts::PI * r3
}

/// Whole particles in `mass` (kg) at `each` (kg), rounded up (saturating;
/// 0 for a non-finite or negative quotient).
fn count_of(mass: f64, each: f64) -> u64 {
    whole((mass / each).ceil())
}

/// `x` as a whole count, saturating at `u64::MAX` (a NaN is 0).
fn whole(x: f64) -> u64 {
    // `as` saturates and maps NaN to 0
    x as u64
}

/// The outputs written every `every` steps (0: none but the last) in the
/// steps after `from` up to `to`: each multiple of `every`, the last step,
/// and the first (step 0) when the span starts there.
fn written(every: u64, from: u64, to: u64) -> u64 {
    let on_grid = to.checked_div(every).map_or(0, |t| t - from / every);
    let last = u64::from(to > from && (every == 0 || !to.is_multiple_of(every)));
    on_grid + last + u64::from(from == 0)
}

/// The estimate of `loaded`'s run; a mass target counts particles at the
/// mean particle mass of its radius distribution, and an inflow what its
/// rate adds until it stops or the run ends.
pub fn estimate(loaded: &Loaded) -> Estimate {
    span(loaded, 0, &super::Plan::new(loaded))
}

/// The estimate of the rest of a run of `loaded` resumed at step `from`
/// to `plan`'s last step: the outputs that part adds (the checkpoints it
/// keeps counted whole), the memory and particles of the run at its end.
pub fn remaining(loaded: &Loaded, from: u64, plan: &super::Plan) -> Estimate {
    span(loaded, from, plan)
}

fn span(loaded: &Loaded, from: u64, plan: &super::Plan) -> Estimate {
    let setup = &loaded.setup;
    let dt = setup.params.dt;
    let to = plan.total_steps.max(from);
    let duration = crate::sim::time_of(to, dt);
    let per_group: Vec<u64> = setup
        .groups
        .iter()
        .map(|g| match g.target {
            Target::Count(n) => n,
            Target::Mass(m) => count_of(m, mean_mass(&g.radius, g.density)),
        })
        .collect();
    let t_from = crate::sim::time_of(from, dt);
    // (particles, particle-seconds from t_from to the end) per inflow
    let (per_inflow, inflow_seconds): (Vec<u64>, Vec<f64>) = setup
        .inflows
        .iter()
        .map(|f| {
            let elapsed = (f.stop.min(duration) - f.start).max(0.0);
            let each = mean_mass(&f.radius, f.density);
            let by_mass = count_of(f.total_mass, each);
            let (by_rate, per_second) = match f.rate {
                Rate::Mass(r) => (count_of(r * elapsed, each), r / each),
                Rate::Particles(r) => (whole((r * elapsed).ceil()), r),
            };
            let n = by_rate.min(by_mass);
            // fed evenly over `feeding` seconds from its start
            let feeding = (n as f64 / per_second).min(elapsed).max(1e-300);
            let present = |t: f64| {
                let u = (t - f.start).max(0.0);
                if u <= feeding {
                    0.5 * u * u / feeding
                } else {
                    u - 0.5 * feeding
                }
            };
            (n, n as f64 * (present(duration) - present(t_from)).max(0.0))
        })
        .unzip();
    let n = per_group
        .iter()
        .chain(&per_inflow)
        .fold(0u64, |a, &b| a.saturating_add(b));
    let packed = |count: u64| MEMORY_PER_PARTICLE.saturating_mul(count);
    let loose: f64 = setup
        .groups
        .iter()
        .zip(&per_group)
        .map(|(g, &count)| {
            let r = g.radius.mean();
            let phi =
                count as f64 * 4.0 / 3.0 * std::f64::consts::PI * r.powi(3) / g.region.volume();
            count as f64
                * (LOOSE_PER_PARTICLE + PER_LISTED_PAIR * listed_pairs(phi, setup.params.skin / r))
        })
        .sum();
    let inflowing = per_inflow.iter().fold(0u64, |a, &b| a.saturating_add(b));
    let memory_placed = BASE_MEMORY
        .saturating_add(whole(loose))
        .saturating_add(packed(inflowing));
    let s = &loaded.scenario;
    let frames = written(plan.frame_every, from, to);
    let walls = WallSet::new(setup.walls.clone());
    let wall_frame = vtu::walls_frame_bytes(&walls.drawn(s.output.plane_display_half));
    // two index entries of about 100 bytes per frame
    let per_frame = vtu::particle_frame_bytes(n)
        .saturating_add(wall_frame)
        .saturating_add(200);
    let layout = crate::output::series::Layout {
        walls: walls.walls.iter().map(|w| w.name.clone()).collect(),
        audit: setup.params.energy_audit,
        materials: s.materials.iter().map(|m| m.name.clone()).collect(),
        inflows: setup.inflows.iter().map(|f| f.name.clone()).collect(),
    };
    let columns = crate::output::series::header(&layout).split(',').count() as u64;
    let rows = written(plan.series_every, from, to);
    let checkpoint = CHECKPOINT_PER_PARTICLE
        .saturating_mul(n)
        .saturating_add(whole(
            CHECKPOINT_PER_CONTACT as f64 * CONTACTS_PER_PARTICLE * n as f64,
        ))
        .saturating_add(loaded.text.len() as u64);
    // the newest `keep` regular ones and the final one
    let regular = if s.checkpoint.interval > 0.0 {
        let every = super::interval_steps(s.checkpoint.interval, dt);
        (to / every - from / every).min(s.checkpoint.keep)
    } else {
        0
    };
    let group_steps = per_group.iter().sum::<u64>() as f64 * (to - from) as f64;
    let particle_steps = group_steps + inflow_seconds.iter().sum::<f64>() / dt;
    Estimate {
        per_group,
        per_inflow,
        particles: n,
        steps: to - from,
        particle_steps,
        memory: BASE_MEMORY.saturating_add(packed(n)),
        memory_placed,
        frames,
        disk_frames: frames.saturating_mul(per_frame),
        disk_series: rows.saturating_mul(columns.saturating_mul(SERIES_PER_COLUMN)),
        disk_checkpoints: (regular + 1).saturating_mul(checkpoint),
    }
}

/// Particle-steps per second of one thread per unit of the clock probe
/// ([`crate::machine::clock_probe`], G/s): the drum and long drum benches
/// give 8.1e6 and 9.4e6 (Zen 2); the lower is taken.
const RATE_PER_PROBE: f64 = 8.0e6;

/// The projected run time (s) on one thread of this machine, from its
/// particle-steps and a clock probe (a few milliseconds); two threads take
/// 0.6-0.7 of it on the drum.
pub fn projected_seconds(e: &Estimate) -> f64 {
    let probe = crate::machine::clock_probe();
    e.particle_steps / (RATE_PER_PROBE * probe)
}

/// Seconds as `3.2 s`, `4 min`, `2.5 h`, `3 days`.
pub fn duration(s: f64) -> String {
    match s {
        _ if s < 120.0 => format!("{s:.1} s"),
        _ if s < 7200.0 => format!("{:.0} min", s / 60.0),
        _ if s < 3.0 * 86400.0 => format!("{:.1} h", s / 3600.0),
        _ => format!("{:.0} days", s / 86400.0),
    }
}

/// The estimate as lines for `scree check` and the start of `scree run`;
/// a run of more than a day on one thread also gets the time at ideal
/// scaling on 16, 128 and 1024 cores (its particle-steps shared evenly),
/// the least a run on that many cores or MPI ranks can take.
pub fn lines(e: &Estimate) -> Vec<String> {
    let one = projected_seconds(e);
    let mut out = vec![
        format!(
            "estimate: {} particles ({}), peak memory about {} as placed, {} once packed",
            e.particles,
            (e.per_group.iter().enumerate())
                .map(|(k, n)| format!("particles[{k}]: {n}"))
                .chain(
                    (e.per_inflow.iter().enumerate())
                        .map(|(k, n)| format!("inflows[{k}]: up to {n}"))
                )
                .collect::<Vec<_>>()
                .join(", "),
            bytes(e.memory_placed),
            bytes(e.memory)
        ),
        format!(
            "estimate: outputs about {} ({} frames {}, checkpoints {}, series {})",
            bytes(e.disk()),
            e.frames,
            bytes(e.disk_frames),
            bytes(e.disk_checkpoints),
            bytes(e.disk_series)
        ),
        format!(
            "estimate: {} steps, {:.3e} particle-steps, about {} on one thread of this machine",
            e.steps,
            e.particle_steps,
            duration(one)
        ),
    ];
    if one > 86400.0 {
        let on = |n: f64| format!("{} on {n}", duration(one / n));
        out.push(format!(
            "estimate: at ideal scaling, at least {}, {} and {} cores",
            on(16.0),
            on(128.0),
            on(1024.0)
        ));
    }
    out
}

/// Memory available to a new process (bytes): `MemAvailable` of
/// `/proc/meminfo`, or less where this process's control group (and every
/// group above it) leaves less below its limit; `None` where neither can
/// be read.
pub fn available_memory() -> Option<u64> {
    let machine = std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|text| {
            let line = text.lines().find(|l| l.starts_with("MemAvailable:"))?;
            let kb: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
            Some(kb * 1024)
        });
    let group = std::fs::read_to_string("/proc/self/cgroup")
        .ok()
        .and_then(|text| cgroup_room(&text, Path::new("/sys/fs/cgroup")));
    match (machine, group) {
        (Some(a), Some(b)) => Some(a.min(b)),
        (a, b) => a.or(b),
    }
}

/// The least room (limit less usage, bytes) of the memory control groups
/// named in `/proc/self/cgroup`'s text, from the group up to the root,
/// under the mount `root`: cgroup v2 (`memory.max`, `memory.current`) or
/// v1 (`memory/.../memory.limit_in_bytes`, `memory.usage_in_bytes`).
/// `None` without a limit.
pub fn cgroup_room(proc_cgroup: &str, root: &Path) -> Option<u64> {
    let read = |p: &Path| -> Option<u64> { std::fs::read_to_string(p).ok()?.trim().parse().ok() };
    let mut least: Option<u64> = None;
    for line in proc_cgroup.lines() {
        let mut parts = line.splitn(3, ':');
        let (_, controllers, path) = (parts.next()?, parts.next()?, parts.next()?);
        let (base, limit, usage) = if controllers.is_empty() {
            (root.to_path_buf(), "memory.max", "memory.current")
        } else if controllers.split(',').any(|c| c == "memory") {
            (
                root.join("memory"),
                "memory.limit_in_bytes",
                "memory.usage_in_bytes",
            )
        } else {
            continue;
        };
        let mut dir = base.join(path.trim_start_matches('/'));
        loop {
            // "max" (v2) does not parse: no limit at this level
            if let (Some(l), Some(u)) = (read(&dir.join(limit)), read(&dir.join(usage))) {
                let room = l.saturating_sub(u);
                least = Some(least.map_or(room, |x| x.min(room)));
            }
            if dir == base || !dir.pop() {
                break;
            }
        }
    }
    least
}

/// Free space (bytes) of the filesystem that `dir` is on (or would be
/// created on: its nearest existing ancestor).
pub fn free_space(dir: &Path) -> Option<u64> {
    let abs = std::path::absolute(dir).ok()?;
    let existing = abs.ancestors().find(|p| p.exists())?;
    fs4::available_space(existing).ok()
}

/// Bytes as `1.23 GB` (SI).
pub fn bytes(b: u64) -> String {
    let b = b as f64;
    match b {
        _ if b >= 1e12 => format!("{:.2} TB", b / 1e12),
        _ if b >= 1e9 => format!("{:.2} GB", b / 1e9),
        _ if b >= 1e6 => format!("{:.1} MB", b / 1e6),
        _ => format!("{:.0} kB", b / 1e3),
    }
}

/// The refusals of a run of `loaded` writing into `out` (none if it fits
/// or `allow_large`): what is needed, what there is, the keys to change.
pub fn refusals(loaded: &Loaded, e: &Estimate, out: Option<&Path>) -> Vec<String> {
    let shorter = format!("lower run.duration (now {} s)", loaded.setup.duration);
    refusals_with(loaded, e, out, &shorter)
}

/// The refusals of the rest of a run of `loaded` resumed in `dir` to
/// `until` seconds ([`remaining`]'s estimate `e`).
pub fn resume_refusals(loaded: &Loaded, e: &Estimate, dir: &Path, until: f64) -> Vec<String> {
    let shorter = format!("resume to an earlier --until (now {until} s)");
    refusals_with(loaded, e, Some(dir), &shorter)
}

/// [`refusals`], with `shorter` the way to a shorter run.
fn refusals_with(loaded: &Loaded, e: &Estimate, out: Option<&Path>, shorter: &str) -> Vec<String> {
    let mut why = Vec::new();
    if let Some(avail) = available_memory()
        && e.memory > avail
    {
        // the largest contributor, a group or an inflow
        let groups = (e.per_group.iter().enumerate()).map(|(k, &n)| (n, k, false));
        let inflows = (e.per_inflow.iter().enumerate()).map(|(k, &n)| (n, k, true));
        let (n, k, inflow) = groups.chain(inflows).max().unwrap_or((0, 0, false));
        let fix = if inflow {
            format!(
                "lower inflows[{k}].mass_rate, its stop or its total_mass (now up to {n} particles)"
            )
        } else {
            format!("lower particles[{k}].count (now {n} particles)")
        };
        why.push(format!(
            "{} particles need about {} of memory and this machine has {} available: {fix}, or pass --allow-large",
            e.particles,
            bytes(e.memory),
            bytes(avail)
        ));
    }
    if let Some(dir) = out
        && let Some(free) = free_space(dir)
        && e.disk() > free
    {
        let s = &loaded.scenario;
        why.push(format!(
            "the outputs need about {} ({} frames {}, checkpoints {}, series {}) and {} has {} free: raise output.frame_interval (now {} s) or {shorter}, or pass --allow-large",
            bytes(e.disk()),
            e.frames,
            bytes(e.disk_frames),
            bytes(e.disk_checkpoints),
            bytes(e.disk_series),
            dir.display(),
            bytes(free),
            s.output.frame_interval,
        ));
    }
    why
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The frame size formula is the size of a written frame.
    #[test]
    fn particle_frame_bytes_are_a_written_frame() {
        let dir = std::env::temp_dir().join(format!("scree-estimate-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for n in [1u64, 7, 1606, 12_345] {
            let mut p = crate::state::Particles::default();
            for k in 0..n {
                let x = glam::DVec3::new(k as f64, 0.0, 0.0);
                p.push_sphere(k as u32, x, x, x, 0.5, 1000.0);
            }
            let path = dir.join("p.vtu");
            vtu::write_particles(&path, &p).unwrap();
            let written = std::fs::metadata(&path).unwrap().len();
            assert_eq!(vtu::particle_frame_bytes(n), written, "{n} particles");
        }
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// The room is the least over the group and its parents, v2 and v1;
    /// "max" is no limit.
    #[test]
    fn cgroup_room_is_the_least_up_the_tree() {
        let root = std::env::temp_dir().join(format!("scree-cgroup-{}", std::process::id()));
        let put = |dir: &Path, files: &[(&str, &str)]| {
            std::fs::create_dir_all(dir).unwrap();
            for (f, v) in files {
                std::fs::write(dir.join(f), v).unwrap();
            }
        };
        put(&root, &[("memory.max", "max\n"), ("memory.current", "5\n")]);
        put(
            &root.join("jobs"),
            &[("memory.max", "1000\n"), ("memory.current", "400\n")],
        );
        put(
            &root.join("jobs/me"),
            &[("memory.max", "max\n"), ("memory.current", "300\n")],
        );
        assert_eq!(cgroup_room("0::/jobs/me\n", &root), Some(600));
        assert_eq!(cgroup_room("0::/\n", &root), None);
        let v1 = root.join("memory/box");
        put(
            &v1,
            &[
                ("memory.limit_in_bytes", "2048"),
                ("memory.usage_in_bytes", "2000"),
            ],
        );
        assert_eq!(cgroup_room("4:memory:/box\n1:cpu:/\n", &root), Some(48));
        assert_eq!(cgroup_room("1:cpu:/\n", &root), None);
        let _ = std::fs::remove_dir_all(&root);
    }
}
