//! A uniform grid over the samples' bounding box that remembers a simplex near each cell's center:
//! unrelated queries (batches, the first pose of a drag) start their walk there, a few steps away.

/// Start simplices on a `side^dim` grid.
#[derive(Clone, Debug, Default)]
pub(crate) struct StartGrid {
    lower: Vec<f64>,
    cells_per_unit: Vec<f64>,
    side: usize,
    cells: Vec<u32>,
}

impl StartGrid {
    /// Builds the grid over the box `lower..upper` with about `target` cells (at most 65,536), asking
    /// `locate` for a simplex near each cell center; consecutive centers are mostly neighbours, so
    /// `locate` can walk from its last answer.
    pub fn build(
        lower: &[f64],
        upper: &[f64],
        target: usize,
        mut locate: impl FnMut(&[f64]) -> u32,
    ) -> Self {
        let dim = lower.len();
        let target = target.clamp(1, 65_536) as f64;
        let side = (target.powf(1.0 / dim as f64).floor() as usize).clamp(1, 64);
        let extent: Vec<f64> = lower
            .iter()
            .zip(upper)
            .map(|(l, u)| (u - l).max(1e-12))
            .collect();
        let cells_per_unit: Vec<f64> = extent.iter().map(|e| side as f64 / e).collect();
        let count = side.pow(dim as u32);
        let mut cells = Vec::with_capacity(count);
        let mut center = vec![0.0; dim];
        for index in 0..count {
            // Row-major order: consecutive centers are adjacent but at the end of a row.
            let mut rest = index;
            for c in 0..dim {
                let i = rest % side;
                rest /= side;
                center[c] = lower[c] + (i as f64 + 0.5) / cells_per_unit[c];
            }
            cells.push(locate(&center));
        }
        Self {
            lower: lower.to_vec(),
            cells_per_unit,
            side,
            cells,
        }
    }

    /// A simplex near `z`.
    #[inline]
    pub fn start(&self, z: &[f64]) -> u32 {
        if self.cells.is_empty() {
            return 0;
        }
        let mut flat = 0usize;
        let mut stride = 1usize;
        for c in 0..self.lower.len() {
            let t = (z[c] - self.lower[c]) * self.cells_per_unit[c];
            let i = if t > 0.0 {
                (t as usize).min(self.side - 1)
            } else {
                0
            };
            flat += i * stride;
            stride *= self.side;
        }
        self.cells[flat]
    }
}
