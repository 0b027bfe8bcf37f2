//! A uniform grid over the samples' bounding box that remembers a simplex near each cell: unrelated
//! queries (batches, the first pose of a drag) start their walk there, a few steps away.

/// A cell that no simplex has reached yet.
const EMPTY: u32 = u32::MAX;

/// Start simplices on a `side^dim` grid.
#[derive(Clone, Debug, Default)]
pub(crate) struct StartGrid {
    lower: Vec<f64>,
    cells_per_unit: Vec<f64>,
    side: usize,
    /// The last cell coordinate along an axis, `side - 1`, as a float (for [`Self::clamped_cell`]).
    top: f64,
    cells: Vec<u32>,
}

impl StartGrid {
    /// Builds the grid over the box `lower..upper` with about `target` cells (at most 65,536) from
    /// `simplices` simplices, `centroid(s, out)` writing the centroid of simplex `s`: each cell takes a
    /// simplex whose centroid lies in it, and a cell that holds none the simplex of the nearest cell
    /// that does. Linear in simplices and cells: no walks, so it costs the build little.
    pub fn build(
        lower: &[f64],
        upper: &[f64],
        target: usize,
        simplices: usize,
        mut centroid: impl FnMut(usize, &mut [f64]),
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
        let mut grid = Self {
            lower: lower.to_vec(),
            cells_per_unit,
            side,
            top: (side - 1) as f64,
            cells: Vec::new(),
        };
        if simplices == 0 {
            return grid;
        }
        let count = side.pow(dim as u32);
        let mut cells = vec![EMPTY; count];
        let mut center = vec![0.0; dim];
        for s in 0..simplices {
            centroid(s, &mut center);
            let cell = &mut cells[grid.cell_of(&center)];
            if *cell == EMPTY {
                *cell = s as u32;
            }
        }
        // An empty cell takes the simplex of the nearest filled cell (a breadth-first fill from all the
        // filled cells at once, through the cells' axis neighbours). The cells' grid coordinates are
        // counted up once, so the fill needs no division per cell and axis.
        let mut digits = vec![0u8; count * dim];
        let mut odometer = vec![0usize; dim];
        for i in 0..count {
            for c in 0..dim {
                digits[i * dim + c] = odometer[c] as u8;
            }
            for digit in odometer.iter_mut() {
                *digit += 1;
                if *digit < side {
                    break;
                }
                *digit = 0;
            }
        }
        //
        // Without branches on the cells: whether a neighbour is empty is as good as random, and the
        // tests mispredicted on every few. A neighbour past the grid's edge is the cell itself (never
        // empty), and every neighbour is written to the queue's next place, which only an empty one
        // keeps; the queue has one place more than the grid for the last of those writes.
        let mut queue = vec![0u32; count + 1];
        let mut len = 0;
        for i in 0..count {
            if cells[i] != EMPTY {
                queue[len] = i as u32;
                len += 1;
            }
        }
        let mut head = 0;
        while head < len {
            let i = queue[head] as usize;
            head += 1;
            let simplex = cells[i];
            let mut stride = 1usize;
            for c in 0..dim {
                let along = digits[i * dim + c] as usize;
                let lower = if along > 0 { i - stride } else { i };
                let upper = if along + 1 < side { i + stride } else { i };
                for next in [lower, upper] {
                    let empty = cells[next] == EMPTY;
                    cells[next] = if empty { simplex } else { cells[next] };
                    queue[len] = next as u32;
                    len += usize::from(empty);
                }
                stride *= side;
            }
        }
        grid.cells = cells;
        grid
    }

    /// The coordinate along axis `c` of the cell holding `z` (clamped into the grid).
    #[inline]
    fn axis_cell(&self, z: &[f64], c: usize) -> usize {
        self.clamped_cell((z[c] - self.lower[c]) * self.cells_per_unit[c])
    }

    /// The cell coordinate of grid position `t`, clamped into `0..side`: clamped in floating point
    /// before the conversion, which then needs no saturating `usize` sequence (for `t > 0`,
    /// `⌊min(t, side − 1)⌋ = min(⌊t⌋, side − 1)`; a NaN `t` gives 0).
    #[inline(always)]
    fn clamped_cell(&self, t: f64) -> usize {
        if t > 0.0 {
            t.min(self.top) as u32 as usize
        } else {
            0
        }
    }

    /// The flat index of the cell holding `z` (clamped into the grid).
    #[inline]
    fn cell_of(&self, z: &[f64]) -> usize {
        let mut flat = 0usize;
        let mut stride = 1usize;
        for c in 0..self.lower.len() {
            flat += self.axis_cell(z, c) * stride;
            stride *= self.side;
        }
        flat
    }

    /// Bits of a cell coordinate along one axis.
    fn axis_bits(&self) -> u32 {
        usize::BITS - self.side.saturating_sub(1).leading_zeros()
    }

    /// How many low bits of [`Self::morton`] can be set (at most 6 per axis, 48 in all).
    pub fn morton_bits(&self) -> u32 {
        self.axis_bits() * self.lower.len() as u32
    }

    /// The Morton code of the cell holding `z`: its axis coordinates' bits interleaved, so that
    /// queries sorted by it come in runs of neighbouring cells.
    #[inline]
    pub fn morton(&self, z: &[f64]) -> u64 {
        let bits = self.axis_bits() as usize;
        let dim = self.lower.len();
        let mut key = 0u64;
        for c in 0..dim {
            let i = self.axis_cell(z, c) as u64;
            for b in 0..bits {
                key |= ((i >> b) & 1) << (b * dim + c);
            }
        }
        key
    }

    /// A simplex near `z`.
    #[inline]
    pub fn start(&self, z: &[f64]) -> u32 {
        self.simplex_of_cell(self.cell_of(z))
    }

    /// [`Self::start`] for a dimension `K` known at compile time (the grid's own, else it falls back
    /// to [`Self::start`]): the axes unrolled without bounds checks.
    #[inline(always)]
    pub fn start_k<const K: usize>(&self, z: &[f64]) -> u32 {
        let (Some(lower), Some(per), Some(z)) = (
            self.lower.first_chunk::<K>(),
            self.cells_per_unit.first_chunk::<K>(),
            z.first_chunk::<K>(),
        ) else {
            return self.start(z);
        };
        if self.lower.len() != K {
            return self.start(z);
        }
        let mut flat = 0usize;
        let mut stride = 1usize;
        for c in 0..K {
            flat += self.clamped_cell((z[c] - lower[c]) * per[c]) * stride;
            stride *= self.side;
        }
        self.simplex_of_cell(flat)
    }

    /// The start simplex recorded for flat cell `cell` (simplex 0 where there is none).
    #[inline(always)]
    fn simplex_of_cell(&self, cell: usize) -> u32 {
        match self.cells.get(cell) {
            Some(&s) if s != EMPTY => s,
            _ => 0,
        }
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// The grid coordinates of flat cell `i`.
    fn coords(i: usize, side: usize, dim: usize) -> Vec<usize> {
        (0..dim).map(|c| (i / side.pow(c as u32)) % side).collect()
    }

    #[test]
    fn every_cell_takes_a_simplex_of_a_nearest_filled_cell() {
        // Three "simplices" with centroids in three corners-ish cells of a 3-D grid; every other cell
        // must take one whose cell is nearest in grid steps (the breadth-first fill's distance).
        let centroids = [[0.05, 0.05, 0.05], [0.95, 0.5, 0.1], [0.4, 0.9, 0.95]];
        let grid = StartGrid::build(&[0.0; 3], &[1.0; 3], 7 * 7 * 7, 3, |s, out| {
            out.copy_from_slice(&centroids[s])
        });
        let side = grid.side;
        assert!(side >= 4, "side {side}");
        let filled: Vec<usize> = centroids.iter().map(|c| grid.cell_of(c)).collect();
        let steps = |a: usize, b: usize| -> usize {
            coords(a, side, 3)
                .iter()
                .zip(coords(b, side, 3))
                .map(|(x, y)| x.abs_diff(y))
                .sum()
        };
        for i in 0..grid.cells.len() {
            let s = grid.cells[i];
            assert!(s < 3, "cell {i} left empty");
            let nearest = filled.iter().map(|&f| steps(i, f)).min().unwrap();
            assert_eq!(steps(i, filled[s as usize]), nearest, "cell {i}");
        }
        for (s, c) in centroids.iter().enumerate() {
            assert_eq!(grid.start(c), s as u32);
        }
    }
}
