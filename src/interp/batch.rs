//! Batches of queries: sorted along the start grid's Morton curve, split over the cores, each chunk
//! walked from its previous answer, the rows put back in the caller's order.
//!
//! A batch row is bit for bit the weights [`PoseSpace::weights`] gives the same pose: a walk from the
//! previous answer is kept only where the simplex it reaches is certified to be the only one holding
//! the pose (see `Complex::unique`), and everything else (a pose near a face, outside the hull) is
//! located exactly as a fresh query is.

use super::complex::Complex;
use super::error::QueryError;
use super::locate::{Locator, MAX_DIM};
use super::parallel;
use super::pose_space::{PoseSpace, is_partition};
use super::weights::{BatchWeights, BatchWork, Row, Table};

/// Fewest queries worth a share of their own on rayon's pool (handing a share over costs a few
/// microseconds there; a thread of its own cost about 55 µs to start on the 2-core VM).
const PER_THREAD: usize = 2048;

/// Fewest simplices for which a batch is sorted along the Morton curve before it is walked: below
/// that the complex stays in cache and the grid's start simplex is a step or two away, so the sort
/// costs more than it saves (measured: it pays at d = 6, N = 200, 62,270 simplices, not at d = 6,
/// N = 50, 5,255).
const SORT_SIMPLICES: usize = 8192;

impl PoseSpace {
    /// Weights of many poses (`dim` values each, row-major, in the DOFs' units) into `out`, one row per
    /// pose in the caller's order, each row bit for bit what [`Self::weights`] gives that pose (a
    /// pose with a non-finite value gets an empty row, as there; [`Self::batch_error`] names it). The
    /// batch is split over the cores (on rayon's global pool, so no thread is started per batch; the
    /// calling thread waits); on large pose spaces each share is sorted along the Morton curve
    /// of the start grid and walked from one answer to the next. `out` keeps its memory between
    /// batches: once warm a batch allocates nothing.
    pub fn weights_batch(&self, poses: &[f64], out: &mut BatchWeights) {
        let dim = self.dim();
        let count = poses.len() / dim;
        let poses = &poses[..count * dim];
        let threads = parallel::cores().min(count / PER_THREAD).max(1);
        let per = count.div_ceil(threads).max(1);
        let parts = count.div_ceil(per).max(1);
        let mut work = std::mem::take(&mut out.work);
        work.resize_with(parts, BatchWork::default);
        let mut table = Table {
            offsets: std::mem::take(&mut out.offsets),
            samples: std::mem::take(&mut out.samples),
            values: std::mem::take(&mut out.values),
        };
        table.clear();
        let (first, rest) = work.split_at_mut(1);
        let mut chunks = poses.chunks(per * dim);
        let head = chunks.next().unwrap_or(&[]);
        if rest.is_empty() {
            self.batch_chunk(head, &mut table, &mut first[0]);
        } else {
            rayon::scope(|scope| {
                for (chunk, w) in chunks.zip(rest.iter_mut()) {
                    scope.spawn(move |_| {
                        let mut part = std::mem::take(&mut w.table);
                        part.clear();
                        self.batch_chunk(chunk, &mut part, w);
                        w.table = part;
                    });
                }
                self.batch_chunk(head, &mut table, &mut first[0]);
            });
            for w in rest.iter() {
                table.append(&w.table);
            }
        }
        out.offsets = table.offsets;
        out.samples = table.samples;
        out.values = table.values;
        out.work = work;
    }

    /// The first pose of a batch that [`Self::evaluate`] would refuse, with its error (a trailing
    /// pose of fewer than `dim` values is a [`QueryError::WrongLength`]); `None` if every pose is valid.
    pub fn batch_error(&self, poses: &[f64]) -> Option<(usize, QueryError)> {
        let dim = self.dim();
        for (i, pose) in poses.chunks(dim).enumerate() {
            if pose.len() != dim {
                return Some((
                    i,
                    QueryError::WrongLength {
                        expected: dim,
                        found: pose.len(),
                    },
                ));
            }
            if let Some((dof, &value)) = pose.iter().enumerate().find(|(_, v)| !v.is_finite()) {
                return Some((i, QueryError::NonFinite { dof, value }));
            }
        }
        None
    }

    /// One thread's share: rows appended to `table` in the caller's order. In a full-rank space each
    /// row is computed for the working dimension known at compile time ([`Self::batch_row_k`]).
    fn batch_chunk(&self, poses: &[f64], table: &mut Table, work: &mut BatchWork) {
        let Some(complex) = self.complex().filter(|_| self.is_full_rank()) else {
            return self.batch_chunk_with(poses, table, work, |pose, locator, row, table| {
                table.push_row(self.batch_row(pose, locator, row));
            });
        };
        macro_rules! rows_k {
            ($k:literal, $w:literal) => {
                self.batch_chunk_with(poses, table, work, |pose, locator, row, table| {
                    self.batch_row_k::<$k, $w>(complex, pose, locator, row, table)
                })
            };
        }
        match complex.dim {
            1 => rows_k!(1, 2),
            2 => rows_k!(2, 3),
            3 => rows_k!(3, 4),
            4 => rows_k!(4, 5),
            5 => rows_k!(5, 6),
            6 => rows_k!(6, 7),
            7 => rows_k!(7, 8),
            _ => rows_k!(8, 9),
        }
    }

    /// [`Self::batch_chunk`] with `push_row(pose, locator, row, table)` appending one pose's row.
    #[inline(always)]
    fn batch_chunk_with(
        &self,
        poses: &[f64],
        table: &mut Table,
        work: &mut BatchWork,
        mut push_row: impl FnMut(&[f64], &mut Locator, &mut Row, &mut Table),
    ) {
        let dim = self.dim();
        let n = poses.len() / dim;
        let per_row = self.rank() + 1;
        let mut row = Row::default();
        let grid = match self.complex() {
            Some(c) if c.len() >= SORT_SIMPLICES && n > 1 => &c.grid,
            _ => {
                table.offsets.reserve(n);
                table.samples.reserve(n * per_row);
                table.values.reserve(n * per_row);
                let mut locator = Locator::for_batch(false);
                for pose in poses.chunks_exact(dim) {
                    push_row(pose, &mut locator, &mut row, table);
                }
                return;
            }
        };
        // Sort along the Morton curve of the start grid (a radix sort: linear in the batch).
        work.keys.clear();
        let rank = self.rank();
        for (i, pose) in poses.chunks_exact(dim).enumerate() {
            let mut key = 0;
            if pose.iter().all(|v| v.is_finite()) {
                let mut u = [0.0; MAX_DIM];
                self.normalize_into(pose, &mut u[..dim]);
                let mut z = [0.0; MAX_DIM];
                self.project_working(&u[..dim], &mut z[..rank]);
                key = grid.morton(&z[..rank]);
            }
            work.keys.push((key, i as u32));
        }
        radix_sort(&mut work.keys, &mut work.spare, grid.morton_bits());
        work.sorted.clear();
        work.sorted.offsets.reserve(n);
        work.sorted.samples.reserve(n * per_row);
        work.sorted.values.reserve(n * per_row);
        work.rank.clear();
        work.rank.resize(n, 0);
        let mut locator = Locator::for_batch(true);
        let mut previous = u64::MAX;
        for (at, &(key, i)) in work.keys.iter().enumerate() {
            // Walk from the last answer within a grid cell; into a new cell, the cell's own start
            // simplex is nearer (a query's Morton neighbour may be several cells away).
            locator.walk_from_last(key == previous);
            previous = key;
            let i = i as usize;
            let pose = &poses[i * dim..(i + 1) * dim];
            push_row(pose, &mut locator, &mut row, &mut work.sorted);
            work.rank[i] = at as u32;
        }
        table.offsets.reserve(n);
        table.samples.reserve(work.sorted.samples.len());
        table.values.reserve(work.sorted.values.len());
        for &at in &work.rank {
            table.copy_row(&work.sorted, at as usize);
        }
    }

    /// The finished row of one pose: what [`Self::weights`] computes, with the batch's locator.
    #[inline]
    fn batch_row<'r>(
        &self,
        pose: &[f64],
        locator: &mut Locator,
        row: &'r mut Row,
    ) -> &'r [(usize, f64)] {
        row.clear();
        if pose.iter().all(|v| v.is_finite()) {
            let dim = self.dim();
            let mut u = [0.0; MAX_DIM];
            self.normalize_into(pose, &mut u[..dim]);
            if let Some(complex) = self.complex() {
                let (blend, _) = self.blend(complex, &u[..dim], locator);
                if let Some(kept) = blend.plain_entries(complex, row.scratch()) {
                    return &row.scratch()[..kept];
                }
                blend.emit(complex, &mut |s, w| row.push(s, w));
            } else {
                self.single(&u[..dim], &mut |s, w| row.push(s, w));
            }
            self.finish_batch_row(&u[..dim], row);
        }
        row.finish()
    }

    /// [`Self::batch_row`] appended to `table`, in a full-rank space of working dimension `K`
    /// (simplices of `W = K + 1` vertices) known at compile time: the same arithmetic in the same
    /// order, so the same bits, without a dispatch on the dimension or a bounds check per DOF.
    #[inline(always)]
    fn batch_row_k<const K: usize, const W: usize>(
        &self,
        complex: &Complex,
        pose: &[f64],
        locator: &mut Locator,
        row: &mut Row,
        table: &mut Table,
    ) {
        let Some(u) = pose.first_chunk::<K>().and_then(|p| {
            // Every value tested without a branch per value, as a single query does.
            let finite = p.iter().fold(true, |finite, v| finite & v.is_finite());
            if finite { self.normalize_k(p) } else { None }
        }) else {
            return table.push_row(self.batch_row(pose, locator, row));
        };
        let (blend, _) = self.blend_with(complex, &u, |z| complex.locate_k::<K>(z, locator));
        if let Some(kept) = blend.plain_entries_n::<W>(complex, row.scratch()) {
            return table.push_row(&row.scratch()[..kept]);
        }
        row.clear();
        blend.emit(complex, &mut |s, w| row.push(s, w));
        self.finish_batch_row(&u, row);
        table.push_row(row.finish());
    }

    /// A general row's safety net: the nearest sample's weights where the row is not a partition of
    /// unity (as [`Self::weights`] does).
    #[inline]
    fn finish_batch_row(&self, u: &[f64], row: &mut Row) {
        if !is_partition(row.as_slice().iter().map(|p| p.1)) {
            row.clear();
            self.nearest_sample(u, &mut |s, w| row.push(s, w));
        }
    }
}

/// Sorts `keys` by their low `bits` bits (stable, least significant byte first), with `spare` as the
/// second buffer.
fn radix_sort(keys: &mut Vec<(u64, u32)>, spare: &mut Vec<(u64, u32)>, bits: u32) {
    let passes = bits.div_ceil(8);
    spare.clear();
    spare.resize(keys.len(), (0, 0));
    for pass in 0..passes {
        let shift = 8 * pass;
        let mut counts = [0usize; 257];
        for &(k, _) in keys.iter() {
            counts[((k >> shift) & 0xff) as usize + 1] += 1;
        }
        if counts.contains(&keys.len()) {
            continue;
        }
        for b in 1..257 {
            counts[b] += counts[b - 1];
        }
        for &e in keys.iter() {
            let b = ((e.0 >> shift) & 0xff) as usize;
            spare[counts[b]] = e;
            counts[b] += 1;
        }
        std::mem::swap(keys, spare);
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    #[test]
    fn the_radix_sort_sorts_stably() {
        let mut s = 9u64;
        let mut keys: Vec<(u64, u32)> = (0..5000)
            .map(|i| {
                s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
                ((s >> 40) & 0x3ffff, i)
            })
            .collect();
        let mut expected = keys.clone();
        expected.sort_by_key(|e| e.0);
        radix_sort(&mut keys, &mut Vec::new(), 18);
        assert_eq!(keys, expected);
    }
}
