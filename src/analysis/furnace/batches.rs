//! Which batch a particle belongs to, which batches are coke, and which
//! frame ends each batch (the rules of [`super`]'s docs).

use super::Options;
use crate::furnace::BatchInfo;

/// The batch (index into `batches`) of a particle of `material` first
/// seen at time `t` (s): of the batches of that material whose feed
/// started at or before `t`, the one that started last.
pub fn batch_of(batches: &[BatchInfo], material: u16, t: f64) -> Option<usize> {
    (0..batches.len())
        .filter(|&b| batches[b].material == material && batches[b].feed_start <= t)
        .max_by(|&a, &b| batches[a].feed_start.total_cmp(&batches[b].feed_start))
}

/// Whether batch `b` is coke (see the module's docs).
pub fn is_coke(b: &BatchInfo, o: &Options) -> bool {
    match &o.coke_materials {
        Some(list) => list.contains(&b.material_name),
        None => b.material_name.to_lowercase().contains("coke"),
    }
}

/// The index of each batch's end frame among frames at `times` (s): the
/// last frame before the next batch's feed starts, else the last frame;
/// `None` where that frame is before the batch's own feed start.
pub fn end_frames(batches: &[BatchInfo], times: &[f64]) -> Vec<Option<usize>> {
    (0..batches.len())
        .map(|b| {
            let k = match batches.get(b + 1) {
                Some(next) => times.iter().rposition(|&t| t < next.feed_start)?,
                None => times.len().checked_sub(1)?,
            };
            (times[k] >= batches[b].feed_start).then_some(k)
        })
        .collect()
}
