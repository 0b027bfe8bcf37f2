//! Blendshape weights of one pose, and of a batch of poses.

/// The weights of one pose: `(sample, weight)` pairs sorted by sample, each weight positive, summing
/// to 1. Inside a simplex at most `k + 1` samples are on; in a co-spherical cell, the cell's vertices.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Weights {
    entries: Vec<(usize, f64)>,
}

impl Weights {
    /// Builds weights from unsorted pairs that may repeat samples: merges, drops zeros, renormalises.
    pub(crate) fn from_pairs(mut pairs: Vec<(usize, f64)>) -> Self {
        pairs.sort_unstable_by_key(|p| p.0);
        // Merged in place (a dragged pose is evaluated every frame: one allocation, not two).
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
        pairs.truncate(len);
        let mut entries = pairs;
        entries.retain(|e| e.1 > 0.0);
        let total: f64 = entries.iter().map(|e| e.1).sum();
        if total > 0.0 {
            entries.iter_mut().for_each(|e| e.1 /= total);
        }
        Self { entries }
    }

    /// The non-zero `(sample, weight)` pairs, sorted by sample.
    pub fn entries(&self) -> &[(usize, f64)] {
        &self.entries
    }

    /// The weight of `sample` (0 if it is off).
    pub fn get(&self, sample: usize) -> f64 {
        self.entries
            .binary_search_by_key(&sample, |e| e.0)
            .map(|i| self.entries[i].1)
            .unwrap_or(0.0)
    }

    /// How many samples are on.
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether no sample is on (only for an invalid pose).
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    /// One weight per sample, zeros included.
    pub fn to_dense(&self, samples: usize) -> Vec<f64> {
        let mut dense = vec![0.0; samples];
        for &(s, w) in &self.entries {
            if s < samples {
                dense[s] = w;
            }
        }
        dense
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

    /// Makes room for `rows` more rows of about `per_row` entries.
    pub(crate) fn reserve(&mut self, rows: usize, per_row: usize) {
        self.offsets.reserve(rows);
        self.samples.reserve(rows * per_row);
        self.values.reserve(rows * per_row);
    }

    pub(crate) fn clear(&mut self) {
        self.offsets.clear();
        self.offsets.push(0);
        self.samples.clear();
        self.values.clear();
    }
}
