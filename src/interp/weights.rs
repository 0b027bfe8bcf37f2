//! Blendshape weights of one pose, and of a batch of poses.

use super::blend::Blend;
use super::complex::Complex;

/// Entries a [`Weights`] holds without a heap allocation: every vertex of one simplex at the largest
/// dimension, the common case (a dragged pose is evaluated every frame).
const INLINE: usize = 9;

/// Contributions a [`Row`] collects without a heap allocation (more only where a co-spherical cell's
/// centroid shares its weight).
const ROW_INLINE: usize = 12;

/// The weights of one pose: `(sample, weight)` pairs sorted by sample, each weight positive, summing
/// to 1. Inside a simplex at most `k + 1` samples are on; in a co-spherical cell, the cell's vertices.
#[derive(Clone, Default)]
pub struct Weights {
    len: usize,
    /// The entries while there are at most [`INLINE`] of them.
    inline: [(usize, f64); INLINE],
    /// The entries when there are more.
    heap: Vec<(usize, f64)>,
}

impl PartialEq for Weights {
    fn eq(&self, other: &Self) -> bool {
        self.entries() == other.entries()
    }
}

impl std::fmt::Debug for Weights {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Weights")
            .field("entries", &self.entries())
            .finish()
    }
}

impl Weights {
    /// The weights of a row of unsorted contributions that may repeat samples: merged, zeros dropped,
    /// renormalised ([`Row::finish`], the arithmetic a batch row gets too).
    #[cfg(test)]
    pub(crate) fn from_row(row: &mut Row) -> Self {
        let mut weights = Self::default();
        weights.assign_row(row);
        weights
    }

    /// Sets these weights to those of a row ([`Self::from_row`], in place).
    pub(crate) fn assign_row(&mut self, row: &mut Row) {
        let finished = row.finish();
        self.len = finished.len();
        self.heap.clear();
        if finished.len() <= INLINE {
            self.inline[..finished.len()].copy_from_slice(finished);
        } else {
            self.heap.extend_from_slice(finished);
        }
    }

    /// Sets these weights to those of a blend that is one simplex of real samples at full
    /// weight, finished without a row ([`Blend::plain_entries`]); false, changing nothing, for any
    /// other blend. In place: the caller's result is written once, not moved.
    #[inline]
    pub(super) fn finish_plain(&mut self, blend: &Blend, complex: &Complex) -> bool {
        match blend.plain_entries(complex, &mut self.inline) {
            Some(len) => {
                self.len = len;
                self.heap.clear();
                true
            }
            None => false,
        }
    }

    /// The non-zero `(sample, weight)` pairs, sorted by sample.
    pub fn entries(&self) -> &[(usize, f64)] {
        if self.len <= INLINE {
            &self.inline[..self.len]
        } else {
            &self.heap
        }
    }

    /// The weight of `sample` (0 if it is off).
    pub fn get(&self, sample: usize) -> f64 {
        let entries = self.entries();
        entries
            .binary_search_by_key(&sample, |e| e.0)
            .map(|i| entries[i].1)
            .unwrap_or(0.0)
    }

    /// How many samples are on.
    pub fn len(&self) -> usize {
        self.len
    }

    /// Whether no sample is on (only for an invalid pose).
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// One weight per sample, zeros included.
    pub fn to_dense(&self, samples: usize) -> Vec<f64> {
        let mut dense = vec![0.0; samples];
        for &(s, w) in self.entries() {
            if s < samples {
                dense[s] = w;
            }
        }
        dense
    }
}

/// The `(sample, weight)` contributions of one pose as the engine emits them (unsorted, a sample may
/// repeat), on the stack unless there are many (a co-spherical cell's centroid shares its weight with
/// all its samples).
#[derive(Clone, Debug)]
pub(crate) struct Row {
    len: usize,
    inline: [(usize, f64); ROW_INLINE],
    spill: Vec<(usize, f64)>,
}

impl Default for Row {
    fn default() -> Self {
        Self {
            len: 0,
            inline: [(0, 0.0); ROW_INLINE],
            spill: Vec::new(),
        }
    }
}

impl Row {
    /// Forgets the contributions (keeps any heap room for the next pose).
    #[inline]
    pub fn clear(&mut self) {
        self.len = 0;
        self.spill.clear();
    }

    /// Adds a contribution.
    #[inline]
    pub fn push(&mut self, sample: u32, weight: f64) {
        if self.len < ROW_INLINE {
            self.inline[self.len] = (sample as usize, weight);
        } else {
            if self.len == ROW_INLINE {
                self.spill.clear();
                self.spill.extend_from_slice(&self.inline);
            }
            self.spill.push((sample as usize, weight));
        }
        self.len += 1;
    }

    /// The row's inline room as a buffer for entries finished elsewhere ([`Blend::plain_entries`]),
    /// overwriting any contributions.
    #[inline]
    pub fn scratch(&mut self) -> &mut [(usize, f64)] {
        self.len = 0;
        &mut self.inline
    }

    /// The contributions so far.
    #[inline]
    pub fn as_slice(&self) -> &[(usize, f64)] {
        if self.len <= ROW_INLINE {
            &self.inline[..self.len]
        } else {
            &self.spill
        }
    }

    fn as_mut_slice(&mut self) -> &mut [(usize, f64)] {
        if self.len <= ROW_INLINE {
            &mut self.inline[..self.len]
        } else {
            &mut self.spill
        }
    }

    /// Sorts by sample, merges repeated samples, drops zeros and rescales to sum 1; returns the
    /// finished entries. One function for a single pose and a batch row, so both get the same bits.
    pub fn finish(&mut self) -> &[(usize, f64)] {
        let pairs = self.as_mut_slice();
        pairs.sort_unstable_by_key(|p| p.0);
        let mut len = 0;
        for i in 0..pairs.len() {
            let (s, w) = pairs[i];
            if len > 0 && pairs[len - 1].0 == s {
                pairs[len - 1].1 += w;
            } else {
                pairs[len] = (s, w);
                len += 1;
            }
        }
        let mut kept = 0;
        for i in 0..len {
            if pairs[i].1 > 0.0 {
                pairs[kept] = pairs[i];
                kept += 1;
            }
        }
        rescale_to_one(&mut pairs[..kept]);
        &pairs[..kept]
    }
}

/// Divides finished entries by their sum (taken in their order), the last step of every row's
/// weights: [`Row::finish`] and the plain path ([`Blend::plain_entries`]) share it, so that both
/// give the same bits. Dividing by exactly 1 changes no bit: skipped.
#[inline]
pub(super) fn rescale_to_one(entries: &mut [(usize, f64)]) {
    let total: f64 = entries.iter().map(|e| e.1).sum();
    divide_by_total(entries, total);
}

/// [`rescale_to_one`]'s division, for a caller that summed the entries itself, in their order, as
/// it wrote them (the plain path): the same sum, so the same bits.
#[inline(always)]
pub(super) fn divide_by_total(entries: &mut [(usize, f64)], total: f64) {
    if total > 0.0 && total != 1.0 {
        entries.iter_mut().for_each(|e| e.1 /= total);
    }
}

/// The weights of many poses in one compressed table (one row per pose), reused between batches.
#[derive(Clone, Debug, Default)]
pub struct BatchWeights {
    /// Row `i` is `samples[offsets[i]..offsets[i + 1]]` with `values` alike.
    pub offsets: Vec<usize>,
    /// Sample indices.
    pub samples: Vec<u32>,
    /// Weights, matching `samples`.
    pub values: Vec<f64>,
    /// Per-thread working memory kept between batches, so that a batch allocates nothing once warm.
    pub(crate) work: Vec<BatchWork>,
}

/// One thread's share of a batch: its rows (for every chunk but the first, which writes straight into
/// the caller's table) and the buffers of its sorted walk.
#[derive(Clone, Debug, Default)]
pub(crate) struct BatchWork {
    /// This chunk's rows, in the caller's order.
    pub table: Table,
    /// Rows in walk (Morton) order, before they are put back in the caller's order.
    pub sorted: Table,
    /// `(Morton key, query)` pairs, sorted by key.
    pub keys: Vec<(u64, u32)>,
    /// The radix sort's second buffer.
    pub spare: Vec<(u64, u32)>,
    /// Position of each query in walk order.
    pub rank: Vec<u32>,
}

/// A compressed table of rows, as in [`BatchWeights`].
#[derive(Clone, Debug, Default)]
pub(crate) struct Table {
    pub offsets: Vec<usize>,
    pub samples: Vec<u32>,
    pub values: Vec<f64>,
}

impl Table {
    /// Empties the table (one offset, 0), keeping its memory.
    pub fn clear(&mut self) {
        self.offsets.clear();
        self.offsets.push(0);
        self.samples.clear();
        self.values.clear();
    }

    /// Appends the finished entries of one row.
    #[inline]
    pub fn push_row(&mut self, entries: &[(usize, f64)]) {
        for &(s, w) in entries {
            self.samples.push(s as u32);
            self.values.push(w);
        }
        self.offsets.push(self.samples.len());
    }

    /// Appends row `i` of `other`.
    #[inline]
    pub fn copy_row(&mut self, other: &Table, i: usize) {
        let range = other.offsets[i]..other.offsets[i + 1];
        self.samples
            .extend_from_slice(&other.samples[range.clone()]);
        self.values.extend_from_slice(&other.values[range]);
        self.offsets.push(self.samples.len());
    }

    /// Appends all of `other`'s rows.
    pub fn append(&mut self, other: &Table) {
        let base = self.samples.len();
        self.samples.extend_from_slice(&other.samples);
        self.values.extend_from_slice(&other.values);
        self.offsets
            .extend(other.offsets.iter().skip(1).map(|o| o + base));
    }
}

impl BatchWeights {
    /// Number of poses.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// Whether the batch is empty.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The `(sample, weight)` pairs of pose `i`.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (usize, f64)> + '_ {
        let range = self.offsets[i]..self.offsets[i + 1];
        self.samples[range.clone()]
            .iter()
            .zip(&self.values[range])
            .map(|(&s, &w)| (s as usize, w))
    }
}
