//! Furnace metrics: what each batch of a bell-less top charging program
//! leaves on the burden (docs/furnace.md, "Metrics").
//!
//! The furnace axis is the z axis, up is +z ([`crate::furnace`]). The
//! frames are read once, in time order:
//!
//! - **Batch of a particle.** A particle belongs to the batch whose
//!   material it has and whose feed started last at or before the first
//!   frame the particle appears in ([`batch_of`]); a particle in the run's
//!   first frame, when that frame is at or before the earliest feed start,
//!   is the initial bed and in no batch. Ids are never reused, so the
//!   first frame dates a particle's insertion to within one frame
//!   interval. Limits: two batches of one material whose feeds overlap
//!   cannot be told apart (the later one takes the particles inserted
//!   after its start); a particle inserted in a batch's window but first
//!   written after the next same-material batch's feed start is counted
//!   in the later batch (frames sparser than the gap between such feeds).
//! - **End of a batch.** The last frame before the next batch's feed
//!   starts, else the run's last frame. Its *burden* is the particles
//!   whose centre lies inside the throat radius, below the lowest chute
//!   tip of the program (`pivot_z - L cos(max tilt)`) and that move slower
//!   than [`Options::rest_speed`]: the stream in the air, the particles on
//!   the chute and in the feeder are not burden.
//! - **Profile** h(r) ([`profile`]) of the burden at the end of each
//!   batch; **layer thickness** `h_k(r) - h_(k-1)(r)` (the first batch
//!   against the stock level, `h_0 = 0`); **mass by radius** and **by
//!   sector**, and the **mean diameter** against radius ([`layers`]), of
//!   the batch's burden particles at the end of the batch.
//! - **Ore/coke ratio**, from the end of the last batch: by mass, the
//!   mass of the ore batches' burden particles over the coke batches' in
//!   each annulus (`oc_mass_ratio`); by thickness, the sum of the ore
//!   batches' layer thicknesses over the coke batches' in each annulus
//!   (`oc_thickness_ratio`). A batch is coke when its material's name
//!   contains `coke` (any case), or, with [`Options::coke_materials`],
//!   when its material is in that list; every other batch is ore.
//! - **Landing radius** per ring ([`landing`]), from the frames during the
//!   batch (from its feed start to its end frame).
//! - **Chute torque and power** ([`chute`]) over the same window.

pub mod batches;
pub mod chute;
pub mod compare;
pub mod landing;
pub mod layers;
pub mod profile;
mod text;

pub use batches::{batch_of, end_frames, is_coke};
pub use text::table;

use super::{AnalysisError, Frame, RunDir, series::Table};
use crate::furnace::Layout;
use layers::Grain;
use profile::{Bins, Profile};
use serde::{Deserialize, Serialize};

/// Choices of the furnace metrics.
#[derive(Clone, Debug, PartialEq)]
pub struct Options {
    /// Radial bin width (m); default: twice the mean particle diameter of
    /// the burden at the end of the first batch.
    pub bin_width: Option<f64>,
    /// Number of equal circumferential sectors; default 8 (45 degrees).
    pub sectors: usize,
    /// Particles faster than this (m/s) are not burden; default 0.5.
    pub rest_speed: f64,
    /// A particle below the chute tip lands when its vertical velocity is
    /// no longer below minus this (m/s); default 0.3.
    pub landing_speed: f64,
    /// The coke materials by name; default: those named `*coke*`.
    pub coke_materials: Option<Vec<String>>,
}

impl Default for Options {
    fn default() -> Self {
        Options {
            bin_width: None,
            sectors: 8,
            rest_speed: 0.5,
            landing_speed: 0.3,
            coke_materials: None,
        }
    }
}

/// The furnace metrics of a run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FurnaceMetrics {
    /// Height of the stock level (m), from which h is measured.
    pub stock_level_m: f64,
    /// Radius of the throat (m).
    pub throat_radius_m: f64,
    /// Width of the radial bins (m).
    pub bin_width_m: f64,
    /// Centre radius of each radial bin (m); bin `i` spans
    /// `[i w, (i + 1) w)`.
    pub bin_radius_m: Vec<f64>,
    /// Number of circumferential sectors (sector 0 starts at +x, the
    /// sectors follow counter-clockwise seen from above).
    pub sectors: usize,
    /// Particles of the initial bed (in no batch).
    pub initial_bed_particles: usize,
    /// Particles that fit no batch (a material no batch has, or first
    /// seen before any batch of their material started).
    pub unassigned_particles: usize,
    /// The batches in charging order.
    pub batches: Vec<BatchMetrics>,
    /// The radial ore/coke ratio at the end of the last batch.
    pub ore_coke: OreCoke,
    /// What limits the numbers above.
    pub notes: Vec<String>,
}

/// The metrics of one batch.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BatchMetrics {
    /// The batch's name.
    pub name: String,
    /// Its material's name.
    pub material: String,
    /// `"coke"` or `"ore"`.
    pub kind: String,
    /// When its feed starts (s).
    pub feed_start_s: f64,
    /// When its feed ends (s).
    pub feed_end_s: f64,
    /// Time of the frame at its end (s); `null` if no frame is.
    pub end_time_s: Option<f64>,
    /// Particles of the batch seen in any frame.
    pub particles_charged: usize,
    /// Particles of the batch in the burden at its end.
    pub particles_burden: usize,
    /// Mass of those (kg).
    pub burden_mass_kg: f64,
    /// The burden profile at its end (all burden particles).
    pub profile: Profile,
    /// `h_k(r) - h_(k-1)(r)` per bin (m); `null` where either is missing.
    pub layer_thickness_m: Vec<Option<f64>>,
    /// Mass of the batch's burden particles per annulus (kg).
    pub mass_by_radius_kg: Vec<f64>,
    /// Mass of the batch's burden particles per sector (kg).
    pub sector_mass_kg: Vec<f64>,
    /// `(max - min) / mean` of the sector masses.
    pub sector_mass_range_ratio: Option<f64>,
    /// Coefficient of variation (population) of the sector masses.
    pub sector_mass_cv: Option<f64>,
    /// Number-mean diameter of the batch's burden particles per annulus (m).
    pub mean_diameter_m: Vec<Option<f64>>,
    /// Their number-mean diameter over all annuli (m).
    pub mean_diameter_all_m: Option<f64>,
    /// Segregation index `S(r) = (d(r) - d_all) / d_all` per annulus.
    pub segregation_index: Vec<Option<f64>>,
    /// The landing radius of each ring.
    pub rings: Vec<landing::RingLanding>,
    /// Median time between frames during the batch (s).
    pub frame_interval_s: Option<f64>,
    /// The chute's means from the feed start to the end frame.
    pub chute: chute::ChuteMeans,
}

/// The radial ore/coke ratio.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct OreCoke {
    /// The batches counted as ore.
    pub ore_batches: Vec<String>,
    /// The batches counted as coke.
    pub coke_batches: Vec<String>,
    /// Ore mass over coke mass per annulus (kg/kg); `null` where no coke.
    pub oc_mass_ratio: Vec<Option<f64>>,
    /// Ore layer thickness over coke layer thickness per annulus (m/m);
    /// `null` where a layer is missing or the coke's is not positive.
    pub oc_thickness_ratio: Vec<Option<f64>>,
}

/// What one batch's end frame gives.
#[derive(Default)]
struct EndState {
    time: Option<f64>,
    profile: Option<Profile>,
    burden: Vec<Grain>,
}

/// The furnace metrics of frames at `times` (s), read by `read(k)` in
/// order, with the material densities `densities` (kg/m^3, by material
/// index), gravity `g` (m/s^2, along -z) and the run's `series`.
pub fn metrics(
    layout: &Layout,
    densities: &[f64],
    g: f64,
    times: &[f64],
    mut read: impl FnMut(usize) -> Result<Frame, AnalysisError>,
    series: &Table,
    o: &Options,
) -> Result<FurnaceMetrics, AnalysisError> {
    let batches = &layout.batches;
    if batches.is_empty() {
        return Err(AnalysisError::unfit(
            "the furnace's charging program has no batch",
        ));
    }
    if times.is_empty() {
        return Err(AnalysisError::unfit("the run has no particle frames"));
    }
    for b in batches {
        let d = densities.get(b.material as usize).copied();
        if !d.is_some_and(|d| d.is_finite() && d > 0.0) {
            return Err(AnalysisError::unfit(format!(
                "batch `{}`: its material `{}` (index {}) has no density (kg/m^3)",
                b.name, b.material_name, b.material
            )));
        }
    }
    if let Some(w) = o.bin_width
        && !(w.is_finite() && w > 0.0)
    {
        return Err(AnalysisError::unfit(format!(
            "the radial bin width is {w} m; it must be a positive length"
        )));
    }
    let ends = end_frames(batches, times);
    let max_tilt = (batches.iter().flat_map(|b| &b.rings))
        .map(|r| r.tilt_deg)
        .fold(0.0f64, f64::max);
    let burden_top = layout.pivot.z - layout.chute_length * max_tilt.to_radians().cos();
    let first_feed = batches
        .iter()
        .map(|b| b.feed_start)
        .fold(f64::INFINITY, f64::min);
    let mut followers: Vec<landing::Follower> = batches
        .iter()
        .map(|b| {
            let rings = b
                .rings
                .iter()
                .map(|r| (r.tilt_deg, r.start, r.end))
                .collect();
            landing::Follower::new(
                layout.pivot.z,
                layout.chute_length,
                rings,
                g,
                o.landing_speed,
            )
        })
        .collect();
    let mut owner = std::collections::HashMap::<u32, Option<usize>>::new();
    let (mut initial, mut unassigned) = (0usize, 0usize);
    let mut charged = vec![0usize; batches.len()];
    let mut end: Vec<EndState> = batches.iter().map(|_| EndState::default()).collect();
    let mut bins: Option<Bins> = None;
    let mut oc_mass = Vec::new();
    let last_end = ends.iter().flatten().max().copied();
    for (k, &t) in times.iter().enumerate() {
        // frames after the last batch's end add nothing
        if last_end.is_some_and(|e| k > e) {
            break;
        }
        let f = read(k)?;
        let mut of = Vec::with_capacity(f.len());
        for i in 0..f.len() {
            let id = f.id[i];
            let m = f.material.get(i).copied().unwrap_or(0);
            let b = *owner.entry(id).or_insert_with(|| {
                if k == 0 && t <= first_feed {
                    initial += 1;
                    return None;
                }
                let b = batch_of(batches, m, t);
                match b {
                    Some(b) => charged[b] += 1,
                    None => unassigned += 1,
                }
                b
            });
            if let Some(b) = b
                && t >= batches[b].feed_start
                && ends[b].is_some_and(|e| k <= e)
            {
                followers[b].see(id, t, f.x[i], f.v[i], f.radius[i]);
            }
            of.push(b);
        }
        let burden: Vec<usize> = (0..f.len())
            .filter(|&i| {
                let x = f.x[i];
                x.x.hypot(x.y) < layout.throat_radius
                    && x.z < burden_top
                    && f.v[i].length() < o.rest_speed
            })
            .collect();
        for b in (0..batches.len()).filter(|&b| ends[b] == Some(k)) {
            let bn = *bins.get_or_insert_with(|| {
                let w = o.bin_width.unwrap_or_else(|| {
                    let pick: Vec<usize> = if burden.is_empty() {
                        (0..f.len()).collect()
                    } else {
                        burden.clone()
                    };
                    let d = 2.0 * pick.iter().map(|&i| f.radius[i]).sum::<f64>()
                        / pick.len().max(1) as f64;
                    if d > 0.0 {
                        2.0 * d
                    } else {
                        layout.throat_radius / 20.0
                    }
                });
                Bins::new(w, layout.throat_radius, o.sectors)
            });
            // a batch's particles have its material, whose density is checked
            let grain = |i: usize, c: usize| {
                Grain::new(f.x[i], f.radius[i], densities[batches[c].material as usize])
            };
            end[b] = EndState {
                time: Some(t),
                profile: Some(profile::profile(
                    burden.iter().map(|&i| (f.x[i], f.radius[i])),
                    &bn,
                    layout.stock_level,
                )),
                burden: burden
                    .iter()
                    .filter(|&&i| of[i] == Some(b))
                    .map(|&i| grain(i, b))
                    .collect(),
            };
            if Some(k) == last_end {
                let by_kind = |coke: bool| {
                    let gs: Vec<Grain> = (burden.iter())
                        .filter_map(|&i| Some((i, of[i]?)))
                        .filter(|&(_, c)| is_coke(&batches[c], o) == coke)
                        .map(|(i, c)| grain(i, c))
                        .collect();
                    layers::mass_by_radius(&gs, &bn)
                };
                let (ore, coke) = (by_kind(false), by_kind(true));
                oc_mass = ore
                    .iter()
                    .zip(&coke)
                    .map(|(o, c)| (*c > 0.0).then(|| o / c))
                    .collect();
            }
        }
    }
    let bins = bins.unwrap_or_else(|| {
        Bins::new(
            o.bin_width.unwrap_or(layout.throat_radius / 20.0),
            layout.throat_radius,
            o.sectors,
        )
    });
    let mut notes = Vec::new();
    let mut out = Vec::new();
    let mut below: Vec<Option<f64>> = vec![Some(0.0); bins.count];
    let (mut ore_t, mut coke_t) = (vec![Some(0.0); bins.count], vec![Some(0.0); bins.count]);
    for (b, info) in batches.iter().enumerate() {
        let e = std::mem::take(&mut end[b]);
        let profile = e.profile.unwrap_or_else(|| Profile {
            height_m: vec![None; bins.count],
            sector_height_m: vec![vec![None; bins.count]; bins.sectors],
        });
        if e.time.is_none() {
            notes.push(format!(
                "batch `{}`: no frame between its feed start ({} s) and the next batch's",
                info.name, info.feed_start
            ));
        }
        let thickness = profile::difference(&profile.height_m, &below);
        below = profile.height_m.clone();
        let coke = is_coke(info, o);
        let sum = if coke { &mut coke_t } else { &mut ore_t };
        for (s, t) in sum.iter_mut().zip(&thickness) {
            *s = s.and_then(|s| Some(s + (*t)?));
        }
        let sector = layers::sector_mass(&e.burden, &bins);
        let seg = layers::segregation(&e.burden, &bins);
        let t1 = e.time.unwrap_or(info.feed_end);
        let during: Vec<f64> = (times.iter())
            .filter(|&&t| t >= info.feed_start && t <= t1)
            .copied()
            .collect();
        let frame_interval_s = median(during.windows(2).map(|w| w[1] - w[0]).collect());
        let rings = followers[b].rings();
        if let Some(dt) = frame_interval_s {
            let tilt = info.rings.first().map_or(0.0, |r| r.tilt_deg);
            let drop =
                layout.pivot.z - layout.chute_length * tilt.to_radians().cos() - layout.stock_level;
            let fall = (2.0 * drop.max(0.0) / g).sqrt();
            if dt > 0.5 * fall {
                notes.push(format!(
                    "batch `{}`: frames every {dt:.3} s during the batch, but the fall from the \
                     chute tip to the stock level takes about {fall:.3} s: landing radii need \
                     frames at most {:.3} s apart; without a frame in flight a landing radius \
                     is where the particle was first seen at rest",
                    info.name,
                    0.5 * fall
                ));
            }
        }
        out.push(BatchMetrics {
            name: info.name.clone(),
            material: info.material_name.clone(),
            kind: if coke { "coke" } else { "ore" }.into(),
            feed_start_s: info.feed_start,
            feed_end_s: info.feed_end,
            end_time_s: e.time,
            particles_charged: charged[b],
            particles_burden: e.burden.len(),
            burden_mass_kg: e.burden.iter().map(|g| g.mass).sum(),
            mass_by_radius_kg: layers::mass_by_radius(&e.burden, &bins),
            sector_mass_kg: sector.mass,
            sector_mass_range_ratio: sector.range_ratio,
            sector_mass_cv: sector.cv,
            mean_diameter_m: seg.diameter,
            mean_diameter_all_m: seg.all,
            segregation_index: seg.index,
            chute: chute::means(series, &layout.chute_wall, layout.rpm, info.feed_start, t1),
            profile,
            layer_thickness_m: thickness,
            rings,
            frame_interval_s,
        });
    }
    let (ore_batches, coke_batches): (Vec<&BatchMetrics>, Vec<&BatchMetrics>) =
        out.iter().partition(|b| b.kind == "ore");
    if oc_mass.is_empty() {
        oc_mass = vec![None; bins.count];
    }
    let ore_coke = OreCoke {
        ore_batches: ore_batches.iter().map(|b| b.name.clone()).collect(),
        coke_batches: coke_batches.iter().map(|b| b.name.clone()).collect(),
        oc_mass_ratio: oc_mass,
        oc_thickness_ratio: layers::ratio(&ore_t, &coke_t),
    };
    Ok(FurnaceMetrics {
        stock_level_m: layout.stock_level,
        throat_radius_m: layout.throat_radius,
        bin_width_m: bins.width,
        bin_radius_m: bins.centres(),
        sectors: bins.sectors,
        initial_bed_particles: initial,
        unassigned_particles: unassigned,
        batches: out,
        ore_coke,
        notes,
    })
}

/// The median of `v`, `None` if empty.
fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    (n > 0).then(|| {
        if n % 2 == 1 {
            v[n / 2]
        } else {
            0.5 * (v[n / 2 - 1] + v[n / 2])
        }
    })
}

/// The furnace metrics of a run directory with the furnace `layout`.
pub fn of_run(run: &RunDir, layout: &Layout, o: &Options) -> Result<FurnaceMetrics, AnalysisError> {
    let s = &run.loaded.setup;
    let densities: Vec<f64> = if s.materials.is_empty() {
        vec![run.density()]
    } else {
        s.materials
            .iter()
            .map(|m| m.density.unwrap_or(f64::NAN))
            .collect()
    };
    let g = s.params.gravity;
    if g.z >= 0.0 || g.x.hypot(g.y) > 1e-9 * g.length() {
        return Err(AnalysisError::unfit(format!(
            "a furnace's gravity must point along -z (its axis); the scenario's is {g} m/s^2"
        )));
    }
    let times: Vec<f64> = run.frames.iter().map(|f| f.0).collect();
    metrics(
        layout,
        &densities,
        g.length(),
        &times,
        |k| run.frame(k),
        &run.series,
        o,
    )
}

#[cfg(test)]
mod tests;
