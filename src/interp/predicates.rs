//! Robust orientation and in-sphere predicates in up to 8 dimensions.
//!
//! Each predicate first evaluates its determinant in `f64` with a rigorous error bound: orders up to 5
//! by expansions, larger ones by Gaussian elimination, first without pivoting and then, should a pivot
//! be zero or the bound fail, with partial pivoting (input rounding, Higham's backward error of LU, and
//! a Hadamard-type bound of how far a determinant moves under row perturbations). Only when the bound
//! cannot separate the value from zero is the sign computed exactly ([`super::exact`]). The
//! triangulation's hot paths build their rows straight from the point array and test two cells at once,
//! one per SSE2 lane ([`insphere_filtered_pair`], [`orient_replaced_pair`]). Exact zeros of the in-sphere test are then
//! broken by *simulation of simplicity* on the lifted coordinate: point `i` is lifted to
//! `|p_i|^2 + eps^(1 + priority_i)`, which turns the Delaunay triangulation into a regular triangulation
//! with infinitesimal weights. That triangulation always exists, refines the Delaunay subdivision and
//! needs no further tie-breaking; the co-spherical cells are recovered afterwards by merging.

use super::exact::{self, Sign};
use std::cmp::Ordering;

/// Largest matrix order used: the lifted determinant in 8 dimensions.
pub(crate) const MAX_ORDER: usize = 9;

const UNIT_ROUNDOFF: f64 = f64::EPSILON * 0.5;

/// Sign of an `N × N` determinant from its `f64` approximation, or `None` when rounding could flip it.
///
/// `m` is overwritten by its LU factors; `row_max[i]` is the max-norm of row `i` of `m` and `row_err[i]`
/// bounds the max-norm of the error in row `i` of `m` against the exact matrix (the callers know both
/// from building the rows).
///
/// The bound: Gaussian elimination with partial pivoting computes `L U = A + E` with
/// `|E| <= γ_N |L| |U|` elementwise (Higham, Thm 9.3), and for row perturbations `D`,
/// `|det(A + D) - det(A)| <= prod(|a_i| + |d_i|) - prod |a_i|` in Euclidean row norms (Hadamard);
/// max-norms times `sqrt(N)` bound those.
///
/// Orders up to 5 are expanded instead, straight-line code with no division ([`laplace2_det_sign`]
/// to [`laplace5_det_sign`]); there `input_rel` bounds the input error as a relative error of the
/// permanent (see [`certified_sign`]) and the row bounds are not used.
#[inline]
fn filtered_det_sign<const N: usize>(
    m: &mut [[f64; N]; N],
    row_max: &[f64; N],
    row_err: &[f64; N],
    input_rel: f64,
) -> Option<Sign> {
    match N {
        // One entry, rounded only on input.
        1 => certified_sign(m[0][0], m[0][0].abs(), 0.0, input_rel),
        2 => laplace2_det_sign(&leading(m), input_rel),
        3 => laplace3_det_sign(&leading(m), input_rel),
        4 => laplace4_det_sign(&leading(m), input_rel),
        5 => laplace5_det_sign(&leading(m), input_rel),
        _ => match unpivoted_det_sign(*m, row_max, row_err) {
            Some(sign) => Some(sign),
            None => eliminated_det_sign(m, row_max, row_err),
        },
    }
}

/// The leading `M × M` block of `m` as an array of its own order, for the expansions of a fixed
/// order (called with `M == N`; entries past `N` would read as zero).
#[inline(always)]
fn leading<const M: usize, const N: usize>(m: &[[f64; N]; N]) -> [[f64; M]; M] {
    std::array::from_fn(|i| {
        std::array::from_fn(|j| m.get(i).and_then(|row| row.get(j)).copied().unwrap_or(0.0))
    })
}

/// The first try of [`eliminated_det_sign`]: elimination without pivoting, with the same bound.
///
/// Higham's backward error `|E| <= γ_N |L| |U|` holds for elimination in any row order, and the bound
/// uses the computed `|L| |U|`, so leaving out the pivot search and the row swaps costs certainty only
/// when a small pivot makes the multipliers large: then the bound fails and the pivoted elimination
/// decides (on the build benchmark's sets of 5 and 6 dimensions it never had to).
///
/// The steps are spelled out one per column ([`UnpivotedElimination::step`] with a literal column),
/// so every loop has a constant length and only the entries right of the diagonal are updated.
#[inline]
fn unpivoted_det_sign<const N: usize>(
    m: [[f64; N]; N],
    row_max: &[f64; N],
    row_err: &[f64; N],
) -> Option<Sign> {
    let mut e = UnpivotedElimination {
        m,
        lu_sum: [0.0; N],
        det: 1.0,
        base_product: 1.0,
        relative: 0.0,
        gamma: (N as f64 * UNIT_ROUNDOFF) / (1.0 - N as f64 * UNIT_ROUNDOFF),
    };
    macro_rules! steps {
        ($($k:literal)*) => { $( if $k < N { e.step($k, row_max, row_err)?; } )* };
    }
    steps!(0 1 2 3 4 5 6 7 8);
    certified_elimination_sign(e.det, e.base_product, e.relative, e.gamma, N, false)
}

/// The state of [`unpivoted_det_sign`] between its steps.
struct UnpivotedElimination<const N: usize> {
    m: [[f64; N]; N],
    lu_sum: [f64; N],
    det: f64,
    base_product: f64,
    relative: f64,
    gamma: f64,
}

impl<const N: usize> UnpivotedElimination<N> {
    /// Eliminates column `k` below the diagonal and adds row `k`'s share to the bound; `None` on a
    /// zero pivot or a zero row.
    #[inline(always)]
    fn step(&mut self, k: usize, row_max: &[f64; N], row_err: &[f64; N]) -> Option<()> {
        let pivot_values = self.m[k];
        let pivot = pivot_values[k];
        if pivot == 0.0 || row_max[k] == 0.0 {
            return None;
        }
        self.det *= pivot;
        let mut largest = 0.0f64;
        for v in &pivot_values[k..] {
            largest = larger(largest, v.abs());
        }
        let base = row_max[k] + row_err[k];
        self.base_product *= base;
        self.relative += (row_err[k] + self.gamma * (self.lu_sum[k] + largest)) / base;
        for r in k + 1..N {
            let factor = self.m[r][k] / pivot;
            self.lu_sum[r] += factor.abs() * largest;
            let row = &mut self.m[r];
            for c in k + 1..N {
                row[c] -= factor * pivot_values[c];
            }
        }
        Some(())
    }
}

/// [`filtered_det_sign`] by Gaussian elimination with partial pivoting, for orders 6 to 9.
///
/// Each row's share of the bound is final once the row becomes the pivot, so it is summed then and
/// nothing but the matrix and the running `|L| |U|` sums moves with a row swap. Elimination runs on
/// whole rows (the eliminated columns are zero in both rows up to rounding residue, so this changes
/// nothing the bound uses) to keep the inner loop fixed-length for the compiler. `lu_sum[i]`
/// accumulates `Σ_k |l_ik| max_j |u_kj|` for the row now in position `i`, the part of `|L| |U|` the
/// bound needs, so the multipliers themselves are never stored. Not inlined: it is the rare path,
/// and out of line it does not grow the callers' hot code.
#[inline(never)]
fn eliminated_det_sign<const N: usize>(
    m: &mut [[f64; N]; N],
    row_max: &[f64; N],
    row_err: &[f64; N],
) -> Option<Sign> {
    let n = N as f64;
    let gamma = (n * UNIT_ROUNDOFF) / (1.0 - n * UNIT_ROUNDOFF);
    // Where each row of `m` came from, for its `row_max` and `row_err`.
    let mut origin: [usize; N] = std::array::from_fn(|i| i);
    let mut lu_sum = [0.0f64; N];
    let mut negate = false;
    let mut det = 1.0f64;
    let mut base_product = 1.0f64;
    let mut relative = 0.0f64;
    for k in 0..N {
        let mut pivot_row = k;
        let mut best = m[k][k].abs();
        for r in k + 1..N {
            let v = m[r][k].abs();
            if v > best {
                best = v;
                pivot_row = r;
            }
        }
        if best == 0.0 {
            return None;
        }
        if pivot_row != k {
            // Element by element, so the rows stay in registers.
            for c in 0..N {
                let t = m[k][c];
                m[k][c] = m[pivot_row][c];
                m[pivot_row][c] = t;
            }
            lu_sum.swap(k, pivot_row);
            origin.swap(k, pivot_row);
            negate = !negate;
        }
        let pivot_values = m[k];
        let pivot = pivot_values[k];
        det *= pivot;
        // Row k of U is final; left of the diagonal it holds only elimination residue, which can only
        // make this maximum (and so the bound) larger, and a fixed-length loop is cheaper.
        let mut largest = 0.0f64;
        for v in pivot_values {
            largest = larger(largest, v.abs());
        }
        let o = origin[k];
        let (max, err) = (row_max.get(o).copied()?, row_err.get(o).copied()?);
        if max == 0.0 {
            return None;
        }
        let base = max + err;
        base_product *= base;
        relative += (err + gamma * (lu_sum[k] + largest)) / base;
        for r in k + 1..N {
            let factor = m[r][k] / pivot;
            lu_sum[r] += factor.abs() * largest;
            let row = &mut m[r];
            for c in 0..N {
                row[c] -= factor * pivot_values[c];
            }
        }
    }
    certified_elimination_sign(det, base_product, relative, gamma, N, negate)
}

/// The sign of an eliminated determinant `det` when the bound from its rows' product `base_product`
/// and summed relative errors `relative` cannot flip it (see [`filtered_det_sign`]); `negate` for an
/// odd number of row swaps.
#[inline(always)]
fn certified_elimination_sign(
    det: f64,
    base_product: f64,
    relative: f64,
    gamma: f64,
    order: usize,
    negate: bool,
) -> Option<Sign> {
    if !det.is_finite() || det.abs() < 1e-280 {
        return None;
    }
    // prod(b_i + x_i) - prod b_i <= prod b_i * (sum x_i / b_i) * exp(sum x_i / b_i), and the exponential
    // is below 1.0011 while the sum stays under 1e-3 (past that the filter gives up).
    if relative > 1e-3 || !base_product.is_finite() {
        return None;
    }
    let bound =
        1.0001 * (hadamard(order) * base_product * relative * 1.0011 + gamma * det.abs()) + 1e-300;
    if det.abs() > bound {
        let sign = det.partial_cmp(&0.0).unwrap_or(Ordering::Equal);
        Some(if negate { sign.reverse() } else { sign })
    } else {
        None
    }
}

/// `N^(N/2)`, the factor that turns a product of max-norms into Hadamard's bound, rounded up: a
/// table, because `powf` in the predicates' hot path cost more than the rest of the bound.
#[inline(always)]
fn hadamard(n: usize) -> f64 {
    // 6^3, 7^3.5 = 907.49..., 8^4, 9^4.5 = 19683.
    match n {
        6 => 216.0,
        7 => 907.5,
        8 => 4096.0,
        9 => 19683.0,
        _ => (n as f64).powf(0.5 * n as f64) * (1.0 + 1e-12),
    }
}

/// A bound of `Π_c (1 + ε_c) - 1` for `columns` entries rounded once each (`ε_c = u / (1 - u)`) and
/// `extra` more units of roundoff in one column: the sum of the `ε_c`, times a margin for the
/// higher-order terms (the sum stays below `1e-14`, where `e^S < 1 + 1e-13`).
fn relative_input_error(columns: usize, extra: usize) -> f64 {
    (columns + extra) as f64 * UNIT_ROUNDOFF * 1.000_001
}

/// The larger of two non-negative numbers (no NaN handling, unlike `f64::max`).
#[inline(always)]
pub(crate) fn larger(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// Sign of `det [p_j - p_0]_{j=1..k}`: positive when the `k + 1` points are positively oriented.
pub(crate) fn orient(points: &[&[f64]]) -> Sign {
    let filtered = match points.len() - 1 {
        1 => orient_filtered::<1>(points),
        2 => orient_filtered::<2>(points),
        3 => orient_filtered::<3>(points),
        4 => orient_filtered::<4>(points),
        5 => orient_filtered::<5>(points),
        6 => orient_filtered::<6>(points),
        7 => orient_filtered::<7>(points),
        8 => orient_filtered::<8>(points),
        _ => None,
    };
    filtered.unwrap_or_else(|| exact::orientation_sign(points))
}

#[inline]
fn orient_filtered<const K: usize>(points: &[&[f64]]) -> Option<Sign> {
    let mut m = [[0.0f64; K]; K];
    let mut max = [0.0f64; K];
    let mut err = [0.0f64; K];
    // Fixed-length rows: no bounds check per coordinate.
    let p0 = points.first()?.first_chunk::<K>()?;
    for j in 0..K {
        let p = points.get(j + 1)?.first_chunk::<K>()?;
        let mut largest = 0.0f64;
        for c in 0..K {
            let v = p[c] - p0[c];
            m[j][c] = v;
            largest = larger(largest, v.abs());
        }
        max[j] = largest;
        err[j] = UNIT_ROUNDOFF * largest;
    }
    // Every entry a difference rounded once.
    filtered_det_sign(&mut m, &max, &err, relative_input_error(K, 0))
}

/// Sign of the lifted determinant `det [y_i - q, |y_i - q|^2]_{i=0..k}`.
///
/// For a positively oriented simplex `y` (see [`orient`]) with `k` odd this is negative, and with `k` even
/// positive, exactly when `q` lies strictly inside its circumsphere; [`insphere`] hides that parity.
fn lifted(points: &[&[f64]], q: &[f64]) -> Sign {
    let filtered = match q.len() {
        1 => lifted_filtered::<1, 2>(points, q),
        2 => lifted_filtered::<2, 3>(points, q),
        3 => lifted_filtered::<3, 4>(points, q),
        4 => lifted_filtered::<4, 5>(points, q),
        5 => lifted_filtered::<5, 6>(points, q),
        6 => lifted_filtered::<6, 7>(points, q),
        7 => lifted_filtered::<7, 8>(points, q),
        8 => lifted_filtered::<8, 9>(points, q),
        _ => None,
    };
    filtered.unwrap_or_else(|| exact::lifted_sign(points, q))
}

/// The `f64` filter of [`lifted`] for `K` dimensions (`N = K + 1`).
#[inline]
fn lifted_filtered<const K: usize, const N: usize>(points: &[&[f64]], q: &[f64]) -> Option<Sign> {
    let mut m = [[0.0f64; N]; N];
    let mut max = [0.0f64; N];
    let mut err = [0.0f64; N];
    // Fixed-length rows: no bounds check per coordinate.
    let q = q.first_chunk::<K>()?;
    for (i, y) in points.iter().enumerate().take(N) {
        (max[i], err[i]) = lifted_row(y.first_chunk::<K>()?, q, &mut m[i]);
    }
    // Differences rounded once; the lifted column within (K + 4) u, K + 3 more than once.
    filtered_det_sign(&mut m, &max, &err, relative_input_error(N, K + 3))
}

/// Writes the lifted row `[y - q, |y - q|^2]` of the in-sphere determinant into `row` (`y` and `q`
/// have its length less one) and returns its max-norm and the bound of its error: the differences are
/// rounded once (relative `u`), the sum of squares is within `(k + 4) u`.
#[inline(always)]
fn lifted_row<const N: usize>(y: &[f64], q: &[f64], row: &mut [f64; N]) -> (f64, f64) {
    let k = N - 1;
    let mut norm2 = 0.0;
    let mut largest = 0.0f64;
    for c in 0..k {
        let d = y[c] - q[c];
        row[c] = d;
        norm2 += d * d;
        largest = larger(largest, d.abs());
    }
    row[k] = norm2;
    let err = UNIT_ROUNDOFF * largest + (k as f64 + 4.0) * UNIT_ROUNDOFF * norm2;
    (larger(largest, norm2), err)
}

/// Where `q` lies against the circumsphere of the positively oriented cell `cell` (`N` indices into
/// `points`, `N - 1` coordinates each), like [`insphere_exact`], or `None` when the `f64` filter cannot
/// tell.
///
/// The triangulation's hot path: it builds the lifted rows straight from the point array, without the
/// slices and dispatch of [`insphere_exact`], and leaves exact arithmetic and ties to
/// [`insphere_perturbed`].
#[inline]
pub(crate) fn insphere_filtered<const N: usize>(
    points: &[f64],
    cell: &[u32; N],
    q: &[f64],
) -> Option<Sign> {
    let k = N - 1;
    let q = q.get(..k)?;
    let mut m = [[0.0f64; N]; N];
    let mut max = [0.0f64; N];
    let mut err = [0.0f64; N];
    for (i, &v) in cell.iter().enumerate() {
        let start = v as usize * k;
        (max[i], err[i]) = lifted_row(points.get(start..start + k)?, q, &mut m[i]);
    }
    let s = filtered_det_sign(&mut m, &max, &err, relative_input_error(N, k + 3))?;
    // As in `insphere_exact`.
    Some(if k % 2 == 1 { s.reverse() } else { s })
}

/// [`insphere_filtered`] for two cells against the same point at once, one cell per lane of a pair of
/// `f64`s, for the orders that eliminate (`N` of 6 to 9; smaller orders test one cell after the
/// other).
///
/// Each lane does the arithmetic of [`unpivoted_det_sign`] with its bound, and the compiler turns a
/// pair of lane operations into one SSE2 instruction, so two tests cost little more than one. A zero
/// pivot in either lane stops both; a lane that is `None` is for the caller to test alone, where the
/// pivoted elimination and exact arithmetic are.
#[inline]
pub(crate) fn insphere_filtered_pair<const N: usize>(
    points: &[f64],
    cells: [&[u32; N]; 2],
    q: &[f64],
) -> [Option<Sign>; 2] {
    if N < 6 {
        return cells.map(|cell| insphere_filtered(points, cell, q));
    }
    lifted_pair_sign(points, cells, q).unwrap_or([None, None])
}

/// The body of [`insphere_filtered_pair`]; `None` where a point is missing or a pivot is zero.
#[inline(always)]
fn lifted_pair_sign<const N: usize>(
    points: &[f64],
    cells: [&[u32; N]; 2],
    q: &[f64],
) -> Option<[Option<Sign>; 2]> {
    let k = N - 1;
    let q = q.get(..k)?;
    let mut e = PairElimination::<N>::new();
    for i in 0..N {
        let start = [cells[0][i] as usize * k, cells[1][i] as usize * k];
        let y = [
            points.get(start[0]..start[0] + k)?,
            points.get(start[1]..start[1] + k)?,
        ];
        let mut norm2 = [0.0f64; 2];
        let mut largest = [0.0f64; 2];
        for c in 0..k {
            let d = [y[0][c] - q[c], y[1][c] - q[c]];
            e.m[i][c] = d;
            norm2 = [norm2[0] + d[0] * d[0], norm2[1] + d[1] * d[1]];
            largest = [
                larger(largest[0], d[0].abs()),
                larger(largest[1], d[1].abs()),
            ];
        }
        e.m[i][k] = norm2;
        for l in 0..2 {
            e.max[i][l] = larger(largest[l], norm2[l]);
            // As in `lifted_filtered`.
            e.err[i][l] = UNIT_ROUNDOFF * largest[l] + (k as f64 + 4.0) * UNIT_ROUNDOFF * norm2[l];
        }
    }
    macro_rules! steps {
        ($($k:literal)*) => { $( if $k < N { e.step($k)?; } )* };
    }
    steps!(0 1 2 3 4 5 6 7 8);
    Some(std::array::from_fn(|l| {
        let s = certified_elimination_sign(
            e.det[l],
            e.base_product[l],
            e.relative[l],
            e.gamma,
            N,
            false,
        )?;
        // As in `insphere_exact`.
        Some(if k % 2 == 1 { s.reverse() } else { s })
    }))
}

/// The orientations of two cells (`W = K + 1` indices into `points`, `K` coordinates each), the
/// point in slot `slots[l]` of cell `l` replaced by `x`, like [`orient`], one cell per lane as in
/// [`insphere_filtered_pair`]; `None` for a lane the unpivoted elimination cannot decide (for `K`
/// below 6, both lanes: the smaller orders have their own expansions in [`orient`]).
#[inline]
pub(crate) fn orient_replaced_pair<const K: usize, const W: usize>(
    points: &[f64],
    cells: [&[u32; W]; 2],
    slots: [usize; 2],
    x: &[f64],
) -> [Option<Sign>; 2] {
    if K < 6 {
        return [None, None];
    }
    orient_pair_sign::<K, W>(points, cells, slots, x).unwrap_or([None, None])
}

/// The body of [`orient_replaced_pair`]; `None` where a point is missing or a pivot is zero.
#[inline(always)]
fn orient_pair_sign<const K: usize, const W: usize>(
    points: &[f64],
    cells: [&[u32; W]; 2],
    slots: [usize; 2],
    x: &[f64],
) -> Option<[Option<Sign>; 2]> {
    let x = x.first_chunk::<K>()?;
    let point = |l: usize, i: usize| -> Option<&[f64; K]> {
        if i == slots[l] {
            Some(x)
        } else {
            let start = *cells[l].get(i)? as usize * K;
            points.get(start..start + K)?.first_chunk::<K>()
        }
    };
    let origin = [point(0, 0)?, point(1, 0)?];
    let mut e = PairElimination::<K>::new();
    for j in 0..K {
        let p = [point(0, j + 1)?, point(1, j + 1)?];
        let mut largest = [0.0f64; 2];
        for c in 0..K {
            let d = [p[0][c] - origin[0][c], p[1][c] - origin[1][c]];
            e.m[j][c] = d;
            largest = [
                larger(largest[0], d[0].abs()),
                larger(largest[1], d[1].abs()),
            ];
        }
        // As in `orient_filtered`: every entry a difference rounded once.
        e.max[j] = largest;
        e.err[j] = [UNIT_ROUNDOFF * largest[0], UNIT_ROUNDOFF * largest[1]];
    }
    macro_rules! steps {
        ($($k:literal)*) => { $( if $k < K { e.step($k)?; } )* };
    }
    steps!(0 1 2 3 4 5 6 7 8);
    Some(std::array::from_fn(|l| {
        certified_elimination_sign(
            e.det[l],
            e.base_product[l],
            e.relative[l],
            e.gamma,
            K,
            false,
        )
    }))
}

/// Two [`UnpivotedElimination`]s side by side, lane `l` of every pair belonging to matrix `l`.
struct PairElimination<const N: usize> {
    m: [[[f64; 2]; N]; N],
    max: [[f64; 2]; N],
    err: [[f64; 2]; N],
    lu_sum: [[f64; 2]; N],
    det: [f64; 2],
    base_product: [f64; 2],
    relative: [f64; 2],
    gamma: f64,
}

impl<const N: usize> PairElimination<N> {
    /// Two zero matrices, for the caller to fill with its rows, their bounds and errors.
    #[inline(always)]
    fn new() -> Self {
        Self {
            m: [[[0.0; 2]; N]; N],
            max: [[0.0; 2]; N],
            err: [[0.0; 2]; N],
            lu_sum: [[0.0; 2]; N],
            det: [1.0; 2],
            base_product: [1.0; 2],
            relative: [0.0; 2],
            gamma: (N as f64 * UNIT_ROUNDOFF) / (1.0 - N as f64 * UNIT_ROUNDOFF),
        }
    }

    /// [`UnpivotedElimination::step`] in both lanes; `None` on a zero pivot or zero row in either.
    #[inline(always)]
    fn step(&mut self, k: usize) -> Option<()> {
        let pivot_values = self.m[k];
        let pivot = pivot_values[k];
        let (max, err) = (self.max[k], self.err[k]);
        if pivot[0] == 0.0 || pivot[1] == 0.0 || max[0] == 0.0 || max[1] == 0.0 {
            return None;
        }
        let mut largest = [0.0f64; 2];
        for v in &pivot_values[k..] {
            largest = [
                larger(largest[0], v[0].abs()),
                larger(largest[1], v[1].abs()),
            ];
        }
        for l in 0..2 {
            self.det[l] *= pivot[l];
            let base = max[l] + err[l];
            self.base_product[l] *= base;
            self.relative[l] += (err[l] + self.gamma * (self.lu_sum[k][l] + largest[l])) / base;
        }
        for r in k + 1..N {
            let factor = [self.m[r][k][0] / pivot[0], self.m[r][k][1] / pivot[1]];
            let sum = self.lu_sum[r];
            self.lu_sum[r] = [
                sum[0] + factor[0].abs() * largest[0],
                sum[1] + factor[1].abs() * largest[1],
            ];
            let row = &mut self.m[r];
            for c in k + 1..N {
                let (a, b) = (row[c], pivot_values[c]);
                row[c] = [a[0] - factor[0] * b[0], a[1] - factor[1] * b[1]];
            }
        }
        Some(())
    }
}

/// The sign of a 2 × 2 determinant (orientation in 2-D, the in-sphere test in 1-D): one difference
/// of two products, so at most 2 roundings on any path; otherwise as [`laplace4_det_sign`].
#[inline]
fn laplace2_det_sign(a: &[[f64; 2]; 2], input_rel: f64) -> Option<Sign> {
    let (det, perm) = minor2(a, 0, 0, 1);
    certified_sign(det, perm, 2.0, input_rel)
}

/// The sign of a 3 × 3 determinant by its expansion along the top row over the three 2 × 2 minors of
/// the bottom rows, straight-line code (the in-sphere test in 2-D, orientation in 3-D). At most 5
/// roundings on any path (the minor 2, the product 1, two additions); otherwise as
/// [`laplace4_det_sign`].
#[inline]
fn laplace3_det_sign(a: &[[f64; 3]; 3], input_rel: f64) -> Option<Sign> {
    let (m12, p12) = minor2(a, 1, 1, 2);
    let (m02, p02) = minor2(a, 1, 0, 2);
    let (m01, p01) = minor2(a, 1, 0, 1);
    let top = &a[0];
    let det = top[0] * m12 - top[1] * m02 + top[2] * m01;
    let perm = top[0].abs() * p12 + top[1].abs() * p02 + top[2].abs() * p01;
    certified_sign(det, perm, 5.0, input_rel)
}

/// The sign of a 4 × 4 determinant by its Laplace expansion along the top two rows: six products of
/// complementary 2 × 2 minors, straight-line code with no division, where elimination pivots one
/// column after another with divisions on the critical path (the in-sphere test in 3-D, orientation
/// in 4-D).
///
/// The bound: the expansion evaluates `det A` with at most 8 roundings on any path (product,
/// difference, product, five additions), so within `γ_8 perm|A|`, and its absolute-value twin is
/// `perm|A|` itself (each of the 24 terms once), computed to within `γ_8` too; the input error adds
/// `input_rel perm|A|` (see [`certified_sign`]).
#[inline]
fn laplace4_det_sign(a: &[[f64; 4]; 4], input_rel: f64) -> Option<Sign> {
    let mut det = 0.0f64;
    let mut perm = 0.0f64;
    for (i, j, k, l, negative) in TOP_PAIRS4 {
        let (top, top_abs) = minor2(a, 0, i, j);
        let (bottom, bottom_abs) = minor2(a, 2, k, l);
        let term = top * bottom;
        det = if negative { det - term } else { det + term };
        perm += top_abs * bottom_abs;
    }
    certified_sign(det, perm, 8.0, input_rel)
}

/// The sign of a 5 × 5 determinant by its Laplace expansion along the top two rows: ten products of a
/// 2 × 2 minor and its complementary 3 × 3 minor, the 3 × 3 minors expanded along their top row over
/// the ten 2 × 2 minors of the bottom two rows (the in-sphere test in 4-D, orientation in 5-D). At most
/// 15 roundings on any path (the bottom minors 2, the 3 × 3 minors 3 more, the product 1, nine
/// additions); otherwise as [`laplace4_det_sign`].
#[inline]
fn laplace5_det_sign(a: &[[f64; 5]; 5], input_rel: f64) -> Option<Sign> {
    let mut bottom = [(0.0f64, 0.0f64); 10];
    for (p, &(l, m)) in PAIRS5.iter().enumerate() {
        bottom[p] = minor2(a, 3, l, m);
    }
    let mut det = 0.0f64;
    let mut perm = 0.0f64;
    for (p, &(i, j)) in PAIRS5.iter().enumerate() {
        let (k, l, m) = COMPLEMENTS5[p];
        let (kl, lm, km) = (pair5(k, l), pair5(l, m), pair5(k, m));
        let row = &a[2];
        let middle = row[k] * bottom[lm].0 - row[l] * bottom[km].0 + row[m] * bottom[kl].0;
        let middle_abs =
            row[k].abs() * bottom[lm].1 + row[l].abs() * bottom[km].1 + row[m].abs() * bottom[kl].1;
        let (top, top_abs) = minor2(a, 0, i, j);
        let term = top * middle;
        det = if (i + j) % 2 == 0 {
            det - term
        } else {
            det + term
        };
        perm += top_abs * middle_abs;
    }
    certified_sign(det, perm, 15.0, input_rel)
}

/// The 2 × 2 minor of rows `r`, `r + 1` and columns `i < j`, and its permanent of absolute values.
#[inline(always)]
fn minor2<const N: usize>(a: &[[f64; N]; N], r: usize, i: usize, j: usize) -> (f64, f64) {
    let (x, y) = (a[r][i] * a[r + 1][j], a[r][j] * a[r + 1][i]);
    (x - y, x.abs() + y.abs())
}

/// The sign of `det` when the rounding of `depth` operations and the input error, both relative to
/// the permanent `perm`, cannot flip it.
///
/// An expansion whose every term passes through at most `depth` roundings is within `γ_depth perm|A|`
/// of `det A`. Every entry of the matrix is within a relative `ε_c` of the exact matrix's (`ε_c` per
/// column), so the exact determinant is within `(Π_c (1 + ε_c) - 1) perm|A|` of `det A`;
/// `input_rel` bounds that factor.
#[inline(always)]
fn certified_sign(det: f64, perm: f64, depth: f64, input_rel: f64) -> Option<Sign> {
    if !(det.is_finite() && perm.is_finite()) || perm < 1e-200 {
        return None;
    }
    let bound =
        (depth * 1.001 * UNIT_ROUNDOFF + input_rel) * perm * (1.0 + (depth + 1.0) * UNIT_ROUNDOFF)
            + 1e-290;
    if det.abs() > bound {
        det.partial_cmp(&0.0)
    } else {
        None
    }
}

/// Column pairs of the top 2 × 2 minors of a 4 × 4 matrix, their complements, and whether the term is
/// subtracted (the Laplace sign `(-1)^(1 + i + j)`).
const TOP_PAIRS4: [(usize, usize, usize, usize, bool); 6] = [
    (0, 1, 2, 3, false),
    (0, 2, 1, 3, true),
    (0, 3, 1, 2, false),
    (1, 2, 0, 3, false),
    (1, 3, 0, 2, true),
    (2, 3, 0, 1, false),
];

/// The ten column pairs of a 5 × 5 matrix in lexicographic order.
const PAIRS5: [(usize, usize); 10] = [
    (0, 1),
    (0, 2),
    (0, 3),
    (0, 4),
    (1, 2),
    (1, 3),
    (1, 4),
    (2, 3),
    (2, 4),
    (3, 4),
];

/// The complement of each pair of [`PAIRS5`], ascending.
const COMPLEMENTS5: [(usize, usize, usize); 10] = [
    (2, 3, 4),
    (1, 3, 4),
    (1, 2, 4),
    (1, 2, 3),
    (0, 3, 4),
    (0, 2, 4),
    (0, 2, 3),
    (0, 1, 4),
    (0, 1, 3),
    (0, 1, 2),
];

/// The index in [`PAIRS5`] of the pair `i < j`.
#[inline(always)]
const fn pair5(i: usize, j: usize) -> usize {
    i * (9 - i) / 2 + j - i - 1
}

/// Where `q` lies against the circumsphere of a simplex, without tie-breaking.
///
/// `Greater` means strictly inside, `Less` strictly outside, `Equal` on the sphere. `simplex` must be
/// positively oriented.
pub(crate) fn insphere_exact(simplex: &[&[f64]], q: &[f64]) -> Sign {
    let s = lifted(simplex, q);
    // The homogeneous form has sign (-1)^k relative to `lifted`; inside is homogeneous > 0 (see tests).
    if q.len() % 2 == 1 { s.reverse() } else { s }
}

/// Whether `q` conflicts with (lies inside the circumsphere of) a positively oriented simplex, with
/// exact ties broken by simulation of simplicity.
///
/// `priority[i]` ranks `simplex[i]` and `q_priority` ranks `q` in one global total order (smaller ranks
/// are perturbed more). The answer never is "on the sphere", and it depends only on the points and
/// their ranks, so every cell that tests the same configuration agrees.
pub(crate) fn insphere_perturbed(
    simplex: &[&[f64]],
    priority: &[u32],
    q: &[f64],
    q_priority: u32,
) -> bool {
    match insphere_exact(simplex, q) {
        Ordering::Greater => return true,
        Ordering::Less => return false,
        Ordering::Equal => {}
    }
    // Homogeneous matrix H with rows [y_j, |y_j|^2 + w_j, 1] for j = 0..k and j = k + 1 for q.
    // d det H / d w_j = (-1)^(j + k) * O_h(all points but j), with O_h the homogeneous orientation
    // det [y, 1] = (-1)^k * orient. Inside <=> det H * O_h(simplex) > 0. The weight with the smallest
    // priority dominates.
    let k = q.len();
    let mut order: [usize; MAX_ORDER + 1] = [0; MAX_ORDER + 1];
    for (i, slot) in order.iter_mut().enumerate().take(k + 2) {
        *slot = i;
    }
    let rank = |j: usize| if j == k + 1 { q_priority } else { priority[j] };
    order[..k + 2].sort_unstable_by_key(|&j| rank(j));
    let mut rest: [&[f64]; MAX_ORDER] = [&[]; MAX_ORDER];
    for &j in &order[..k + 2] {
        if j == k + 1 {
            // Removing q leaves the simplex itself: cofactor (-1)^(2k+1) * O_h(simplex) => outside.
            return false;
        }
        let mut n = 0;
        for (i, p) in simplex.iter().enumerate() {
            if i != j {
                rest[n] = p;
                n += 1;
            }
        }
        rest[n] = q;
        // O_h(points but j, in order) where q is last: with q moved from position k+1 to k... the
        // remaining order is (y_0..y_k without y_j, q), which is exactly the row order of H minus row j.
        let o = orient(&rest[..k + 1]);
        if o == Ordering::Equal {
            continue;
        }
        // cofactor sign: (-1)^(j+k) * (-1)^k * o = (-1)^j * o; O_h(simplex) = (-1)^k * (+1).
        let cofactor_positive = (o == Ordering::Greater) == j.is_multiple_of(2);
        let simplex_h_positive = k.is_multiple_of(2);
        return cofactor_positive == simplex_h_positive;
    }
    false
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::*;

    /// `[trial::<n>(seed), ...]` for each listed order `n`: a seeded trial at several orders in turn.
    macro_rules! at_orders {
        ($trial:ident, $seed:expr, $($n:literal)*) => { [$($trial::<$n>($seed)),*] };
    }

    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Circumcenter of a simplex by solving 2 (y_i - y_0) . c = |y_i|^2 - |y_0|^2.
    fn circumsphere(s: &[Vec<f64>]) -> (Vec<f64>, f64) {
        let k = s.len() - 1;
        let mut a = vec![0.0; k * (k + 1)];
        for i in 1..=k {
            let mut rhs = 0.0;
            for c in 0..k {
                a[(i - 1) * (k + 1) + c] = 2.0 * (s[i][c] - s[0][c]);
                rhs += s[i][c] * s[i][c] - s[0][c] * s[0][c];
            }
            a[(i - 1) * (k + 1) + k] = rhs;
        }
        // Gauss-Jordan.
        for col in 0..k {
            let piv = (col..k)
                .max_by(|&x, &y| {
                    a[x * (k + 1) + col]
                        .abs()
                        .total_cmp(&a[y * (k + 1) + col].abs())
                })
                .unwrap_or(col);
            for c in 0..=k {
                a.swap(col * (k + 1) + c, piv * (k + 1) + c);
            }
            let p = a[col * (k + 1) + col];
            for r in 0..k {
                if r != col {
                    let f = a[r * (k + 1) + col] / p;
                    for c in 0..=k {
                        a[r * (k + 1) + c] -= f * a[col * (k + 1) + c];
                    }
                }
            }
        }
        let center: Vec<f64> = (0..k)
            .map(|c| a[c * (k + 1) + k] / a[c * (k + 1) + c])
            .collect();
        let r2 = (0..k).map(|c| (s[0][c] - center[c]).powi(2)).sum();
        (center, r2)
    }

    #[test]
    fn insphere_matches_circumsphere_distance_in_every_dimension() {
        let mut seed = 7u64;
        for k in 1..=8 {
            let mut checked = 0;
            while checked < 40 {
                let mut s: Vec<Vec<f64>> = (0..=k)
                    .map(|_| (0..k).map(|_| lcg(&mut seed)).collect())
                    .collect();
                let refs: Vec<&[f64]> = s.iter().map(|v| v.as_slice()).collect();
                match orient(&refs) {
                    Ordering::Less => s.swap(0, 1),
                    Ordering::Equal => continue,
                    Ordering::Greater => {}
                }
                let refs: Vec<&[f64]> = s.iter().map(|v| v.as_slice()).collect();
                assert_eq!(orient(&refs), Ordering::Greater);
                let (center, r2) = circumsphere(&s);
                let q: Vec<f64> = (0..k).map(|_| lcg(&mut seed) * 1.5 - 0.25).collect();
                let d2: f64 = (0..k).map(|c| (q[c] - center[c]).powi(2)).sum();
                if (d2 - r2).abs() < 1e-6 * r2 {
                    continue;
                }
                let expected = if d2 < r2 {
                    Ordering::Greater
                } else {
                    Ordering::Less
                };
                assert_eq!(insphere_exact(&refs, &q), expected, "k = {k}");
                checked += 1;
            }
        }
    }

    #[test]
    fn the_3x3_and_2x2_filters_agree_with_the_exact_sign_near_singular_matrices() {
        // The third row a combination of the first two, exactly or up to a tiny offset: the filter
        // must give the exact sign or decline. det [a; b; c] is the orientation of (0, a, b, c).
        let mut seed = 3u64;
        let (mut declined, mut decided) = (0, 0);
        for trial in 0..2000 {
            let a: [f64; 3] = [lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)];
            let b: [f64; 3] = [lcg(&mut seed), lcg(&mut seed), lcg(&mut seed)];
            let (s, t) = (lcg(&mut seed), lcg(&mut seed));
            let offset = match trial % 4 {
                0 => 0.0,
                1 => 0.1 * lcg(&mut seed),
                _ => 1e-17 * lcg(&mut seed) - 5e-18,
            };
            let c: [f64; 3] = std::array::from_fn(|i| s * a[i] + t * b[i] + offset);
            let exact = exact::orientation_sign(&[&[0.0; 3], &a, &b, &c]);
            match laplace3_det_sign(&[a, b, c], 0.0) {
                Some(sign) => {
                    assert_eq!(sign, exact, "trial {trial}");
                    decided += 1;
                }
                None => declined += 1,
            }
            // The same in 2-D: det [a; b] with b a multiple of a, exactly or nearly.
            let a2 = [a[0], a[1]];
            let b2 = [s * a[0] + offset, s * a[1]];
            let exact2 = exact::orientation_sign(&[&[0.0; 2], &a2, &b2]);
            match laplace2_det_sign(&[a2, b2], 0.0) {
                Some(sign) => {
                    assert_eq!(sign, exact2, "trial {trial}, 2 x 2");
                    decided += 1;
                }
                None => declined += 1,
            }
        }
        assert!(
            declined > 100,
            "near-singular matrices are left to exact arithmetic"
        );
        assert!(decided > 400, "well-separated ones are decided");
    }

    #[test]
    fn the_laplace_filters_agree_with_the_exact_sign_near_cospherical_points() {
        // K + 1 points on a sphere and one more on it, near it (1e-16 to 1e-9 off) or anywhere: the
        // filtered in-sphere test (Laplace expansion for K = 3 and 4) must give the exact sign or
        // decline.
        fn trials<const K: usize, const N: usize>(seed: &mut u64) -> (usize, usize) {
            let (mut declined, mut decided) = (0, 0);
            let on_sphere = |seed: &mut u64, centre: &[f64; K], radius: f64| -> [f64; K] {
                let dir: [f64; K] = std::array::from_fn(|_| lcg(seed) - 0.5);
                let norm = dir.iter().map(|x| x * x).sum::<f64>().sqrt().max(1e-3);
                std::array::from_fn(|c| centre[c] + radius * dir[c] / norm)
            };
            for trial in 0..3000 {
                let centre: [f64; K] = std::array::from_fn(|_| lcg(seed));
                let radius = 0.1 + lcg(seed);
                let points: Vec<[f64; K]> =
                    (0..N).map(|_| on_sphere(seed, &centre, radius)).collect();
                let off = match trial % 5 {
                    0 => 0.0,
                    1 => 1e-16 * (lcg(seed) - 0.5),
                    2 => 1e-12 * (lcg(seed) - 0.5),
                    3 => 1e-9 * (lcg(seed) - 0.5),
                    _ => lcg(seed) - 0.5,
                };
                let q = on_sphere(seed, &centre, radius + off);
                let refs: Vec<&[f64]> = points.iter().map(|p| p.as_slice()).collect();
                let exact = exact::lifted_sign(&refs, &q);
                match lifted_filtered::<K, N>(&refs, &q) {
                    Some(sign) => {
                        assert_eq!(sign, exact, "K = {K}, trial {trial}");
                        decided += 1;
                    }
                    None => declined += 1,
                }
                assert_eq!(lifted(&refs, &q), exact, "K = {K}, trial {trial}");
            }
            (declined, decided)
        }
        let mut seed = 11u64;
        // Orders 4 and 5 are the Laplace expansions, which decide points 1e-12 off the sphere; 6 to 8
        // the eliminations, whose Hadamard-type bound decides the clear cases (600 of the 3000) and
        // some of those 1e-9 off.
        for (declined, decided, at_least) in [
            (trials::<3, 4>(&mut seed), 1500),
            (trials::<4, 5>(&mut seed), 1500),
            (trials::<5, 6>(&mut seed), 650),
            (trials::<6, 7>(&mut seed), 650),
            (trials::<7, 8>(&mut seed), 650),
        ]
        .map(|((declined, decided), at_least)| (declined, decided, at_least))
        {
            assert!(declined > 300, "co-spherical cases go to exact arithmetic");
            assert!(decided > at_least, "clear cases are decided in f64");
        }
    }

    #[test]
    fn the_laplace_filters_agree_with_the_exact_sign_near_flat_simplices() {
        // Orientation in 4-D and 5-D (Laplace expansion) of a simplex whose last vertex lies in the
        // affine hull of the others, exactly (up to the rounding of its coordinates), 1e-17 off or
        // anywhere: the filter gives the exact sign or declines.
        fn trials<const K: usize>(seed: &mut u64) -> (usize, usize) {
            let (mut declined, mut decided) = (0, 0);
            for trial in 0..3000 {
                let mut points: Vec<[f64; K]> =
                    (0..K).map(|_| std::array::from_fn(|_| lcg(seed))).collect();
                let weights: Vec<f64> = (0..K).map(|_| lcg(seed)).collect();
                let total: f64 = weights.iter().sum();
                let off = match trial % 3 {
                    0 => 0.0,
                    1 => 1e-17 * (lcg(seed) - 0.5),
                    _ => 0.1 * (lcg(seed) - 0.5),
                };
                let last: [f64; K] = std::array::from_fn(|c| {
                    points
                        .iter()
                        .zip(&weights)
                        .map(|(p, w)| p[c] * w)
                        .sum::<f64>()
                        / total
                        + off
                });
                points.push(last);
                let refs: Vec<&[f64]> = points.iter().map(|p| p.as_slice()).collect();
                let exact = exact::orientation_sign(&refs);
                match orient_filtered::<K>(&refs) {
                    Some(sign) => {
                        assert_eq!(sign, exact, "K = {K}, trial {trial}");
                        decided += 1;
                    }
                    None => declined += 1,
                }
            }
            (declined, decided)
        }
        let mut seed = 5u64;
        // Orders 4 and 5 are the Laplace expansions, 6 to 8 the eliminations.
        for (declined, decided) in at_orders!(trials, &mut seed, 4 5 6 7 8) {
            assert!(declined > 300, "flat simplices go to exact arithmetic");
            assert!(decided > 800, "clear cases are decided in f64");
        }
    }

    #[test]
    fn the_unpivoted_elimination_decides_clear_cases_and_leaves_zero_pivots_to_the_pivoted_one() {
        // Random simplices in 6-D: the first try decides nearly all of them, with the exact sign.
        let mut seed = 17u64;
        let mut decided = 0;
        for trial in 0..500 {
            let points: Vec<[f64; 6]> = (0..7)
                .map(|_| std::array::from_fn(|_| lcg(&mut seed)))
                .collect();
            let refs: Vec<&[f64]> = points.iter().map(|p| p.as_slice()).collect();
            let (m, max, err) = difference_rows::<6>(&refs);
            if let Some(sign) = unpivoted_det_sign(m, &max, &err) {
                assert_eq!(sign, exact::orientation_sign(&refs), "trial {trial}");
                decided += 1;
            }
        }
        assert!(
            decided > 490,
            "random simplices need no pivoting: {decided} of 500"
        );
        // Points of a lattice: the first difference has a zero first coordinate, so elimination
        // without row swaps meets a zero pivot; the pivoted elimination still decides, exactly.
        let lattice: [[f64; 6]; 7] = [
            [0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 1.0, 0.5, 0.25, 0.0, 0.75],
            [1.0, 0.0, 0.0, 0.5, 0.25, 0.0],
            [0.0, 0.25, 1.0, 0.0, 0.5, 0.0],
            [0.5, 0.0, 0.0, 1.0, 0.0, 0.25],
            [0.0, 0.5, 0.25, 0.0, 1.0, 0.0],
            [0.25, 0.0, 0.0, 0.0, 0.5, 1.0],
        ];
        let refs: Vec<&[f64]> = lattice.iter().map(|p| p.as_slice()).collect();
        let (m, max, err) = difference_rows::<6>(&refs);
        assert_eq!(m[0][0], 0.0);
        assert_eq!(unpivoted_det_sign(m, &max, &err), None);
        let exact = exact::orientation_sign(&refs);
        assert_ne!(exact, Ordering::Equal);
        assert_eq!(orient_filtered::<6>(&refs), Some(exact));
    }

    /// The difference rows of an orientation test with their max-norms and errors, as
    /// [`orient_filtered`] builds them.
    fn difference_rows<const K: usize>(points: &[&[f64]]) -> ([[f64; K]; K], [f64; K], [f64; K]) {
        let m: [[f64; K]; K] =
            std::array::from_fn(|j| std::array::from_fn(|c| points[j + 1][c] - points[0][c]));
        let max = std::array::from_fn(|j| m[j].iter().fold(0.0f64, |a, v| a.max(v.abs())));
        let err = std::array::from_fn(|j: usize| UNIT_ROUNDOFF * max[j]);
        (m, max, err)
    }

    /// `count` points of `k` coordinates in one array: uniform in the unit box, or on the lattice
    /// `{0, 0.5, 1}^k` (zero differences, so zero pivots, and exact ties) when `lattice`.
    fn sample_points(seed: &mut u64, count: usize, k: usize, lattice: bool) -> Vec<f64> {
        (0..count * k)
            .map(|_| {
                let x = lcg(seed);
                if lattice { (x * 3.0).floor() * 0.5 } else { x }
            })
            .collect()
    }

    /// Orders `cell` (indices into `points`, `k` coordinates each) positively; `false` if it is flat.
    fn orient_cell<const N: usize>(points: &[f64], k: usize, cell: &mut [u32; N]) -> bool {
        let refs: Vec<&[f64]> = cell
            .iter()
            .map(|&v| &points[v as usize * k..(v as usize + 1) * k])
            .collect();
        match orient(&refs) {
            Ordering::Equal => false,
            Ordering::Less => {
                cell.swap(0, 1);
                true
            }
            Ordering::Greater => true,
        }
    }

    #[test]
    fn the_flat_insphere_filter_gives_the_exact_sign_or_declines() {
        // Random cells of 2 to 8 dimensions with their points in one flat array, a quarter of them on
        // a coarse lattice: the filter agrees with `insphere_exact` whenever it decides. A corner of
        // the unit cube against the cell of the origin and the unit vectors is an exact tie (all on
        // the sphere about the cube's centre), which it must decline.
        fn trials<const N: usize>(seed: &mut u64) -> (usize, usize) {
            let k = N - 1;
            let (mut decided, mut declined) = (0, 0);
            for trial in 0..400 {
                let points = sample_points(seed, N + 1, k, trial % 4 == 0);
                let p = |i: usize| &points[i * k..(i + 1) * k];
                let mut cell: [u32; N] = std::array::from_fn(|i| i as u32);
                if !orient_cell(&points, k, &mut cell) {
                    continue;
                }
                let refs: Vec<&[f64]> = cell.iter().map(|&v| p(v as usize)).collect();
                let q = p(N);
                let exact = insphere_exact(&refs, q);
                match insphere_filtered(&points, &cell, q) {
                    Some(sign) => {
                        assert_eq!(sign, exact, "N = {N}, trial {trial}");
                        decided += 1;
                    }
                    None => declined += 1,
                }
            }
            let mut corner: Vec<f64> = vec![0.0; (N + 1) * k];
            for i in 1..N {
                corner[i * k + i - 1] = 1.0;
            }
            corner[N * k] = 1.0;
            corner[N * k + 1] = 1.0;
            let unit: [u32; N] = std::array::from_fn(|i| i as u32);
            let refs: Vec<&[f64]> = (0..N).map(|i| &corner[i * k..(i + 1) * k]).collect();
            assert_eq!(orient(&refs), Ordering::Greater);
            assert_eq!(insphere_exact(&refs, &corner[N * k..]), Ordering::Equal);
            assert_eq!(insphere_filtered(&corner, &unit, &corner[N * k..]), None);
            (decided, declined)
        }
        let mut seed = 23u64;
        for (decided, declined) in at_orders!(trials, &mut seed, 3 4 5 6 7 8 9) {
            assert!(decided > 250, "random cells are decided in f64: {decided}");
            assert!(
                declined < 150,
                "most lattice cells too: {declined} declined"
            );
        }
    }

    #[test]
    fn the_two_lane_insphere_filter_gives_each_cell_its_exact_sign_or_declines() {
        // Pairs of random cells, a third of them on a coarse lattice (zero pivots, ties), against the
        // same point in 2 to 8 dimensions: every decided lane is the exact sign of its own cell, and
        // random cells are decided.
        fn trials<const N: usize>(seed: &mut u64) -> usize {
            let k = N - 1;
            let mut decided = 0;
            for trial in 0..300 {
                let lattice = trial % 3 == 0;
                let points = sample_points(seed, 2 * N + 1, k, lattice);
                let p = |i: usize| &points[i * k..(i + 1) * k];
                let mut cells: [[u32; N]; 2] =
                    std::array::from_fn(|l| std::array::from_fn(|i| (l * N + i) as u32));
                let [first, second] = &mut cells;
                if !(orient_cell(&points, k, first) && orient_cell(&points, k, second)) {
                    continue;
                }
                let q = p(2 * N);
                let signs = insphere_filtered_pair(&points, [&cells[0], &cells[1]], q);
                for (cell, sign) in cells.iter().zip(signs) {
                    let refs: Vec<&[f64]> = cell.iter().map(|&v| p(v as usize)).collect();
                    if let Some(sign) = sign {
                        assert_eq!(sign, insphere_exact(&refs, q), "N = {N}, trial {trial}");
                        if !lattice {
                            decided += 1;
                        }
                    }
                }
            }
            decided
        }
        let mut seed = 29u64;
        for decided in at_orders!(trials, &mut seed, 3 4 5 6 7 8 9) {
            assert!(decided > 350, "random cells are decided: {decided} of 400");
        }
        // A zero pivot in one lane leaves both to the single test; the other lane is not guessed.
        let k = 5;
        let mut points = vec![0.0; 13 * k];
        for i in 1..6 {
            points[i * k + i - 1] = 1.0; // cell 0: the origin and the unit vectors
        }
        for (i, x) in (6..12).zip([0.3, 0.1, 0.7, 0.2, 0.9, 0.4]) {
            for c in 0..k {
                points[i * k + c] = (x * (c + 2) as f64).fract();
            }
        }
        points[12 * k..].copy_from_slice(&[0.0, 0.5, 0.5, 0.5, 0.5]);
        let first: [u32; 6] = [0, 1, 2, 3, 4, 5];
        let second: [u32; 6] = [6, 7, 8, 9, 10, 11];
        assert_eq!(
            insphere_filtered_pair(&points, [&first, &second], &points[12 * k..]),
            [None, None]
        );
    }

    #[test]
    fn the_two_lane_orientation_gives_each_cell_its_exact_sign_or_declines() {
        // Two cells of random points in 6 to 8 dimensions, a different slot of each replaced by the
        // same point (a ghost cell's conflict test), some on a coarse lattice: every decided lane is
        // the exact orientation of its own points.
        fn trials<const K: usize, const W: usize>(seed: &mut u64) -> usize {
            let mut decided = 0;
            for trial in 0..300 {
                let lattice = trial % 3 == 0;
                let points = sample_points(seed, 2 * W + 1, K, lattice);
                let p = |i: usize| &points[i * K..(i + 1) * K];
                let cells: [[u32; W]; 2] =
                    std::array::from_fn(|l| std::array::from_fn(|i| (l * W + i) as u32));
                let slots = [trial % W, (trial / 3 + 1) % W];
                let x = p(2 * W);
                let signs = orient_replaced_pair::<K, W>(&points, [&cells[0], &cells[1]], slots, x);
                for l in 0..2 {
                    let refs: Vec<&[f64]> = (0..W)
                        .map(|i| {
                            if i == slots[l] {
                                x
                            } else {
                                p(cells[l][i] as usize)
                            }
                        })
                        .collect();
                    if let Some(sign) = signs[l] {
                        assert_eq!(
                            sign,
                            exact::orientation_sign(&refs),
                            "K = {K}, trial {trial}"
                        );
                        if !lattice {
                            decided += 1;
                        }
                    }
                }
            }
            decided
        }
        let mut seed = 31u64;
        for decided in [
            trials::<6, 7>(&mut seed),
            trials::<7, 8>(&mut seed),
            trials::<8, 9>(&mut seed),
        ] {
            assert!(decided > 350, "random cells are decided: {decided} of 400");
        }
        // Below 6 dimensions the pair declines: `orient` has faster expansions there.
        let points = [0.0, 0.0, 1.0, 0.0, 0.0, 1.0, 0.5, 0.5];
        assert_eq!(
            orient_replaced_pair::<2, 3>(&points, [&[0, 1, 2], &[0, 1, 2]], [0, 1], &points[6..]),
            [None, None]
        );
    }

    #[test]
    fn filter_defers_to_exact_on_cospherical_points() {
        // Points of a regular grid are co-spherical in many ways: the filter must not claim a sign.
        let s: [&[f64]; 3] = [&[0.0, 0.0], &[1.0, 0.0], &[1.0, 1.0]];
        assert_eq!(orient(&s), Ordering::Greater);
        assert_eq!(insphere_exact(&s, &[0.0, 1.0]), Ordering::Equal);
        // An (irrational-looking) rotation of the square: the corners are co-circular only approximately
        // in f64, and the exact answer must be reported, whatever it is, consistently.
        let a = 0.1f64.cos();
        let b = 0.1f64.sin();
        let r: [&[f64]; 3] = [&[0.0, 0.0], &[a, b], &[a - b, b + a]];
        let q = [-b, a];
        let first = insphere_exact(&r, &q);
        assert_eq!(first, insphere_exact(&r, &q));
    }

    #[test]
    fn perturbed_insphere_breaks_ties_consistently() {
        // Square (0,0) (1,0) (1,1) (0,1): the two triangulations are decided by the ranks alone, and the
        // triangle that keeps the fourth point out is the one the perturbation makes Delaunay.
        let p: [&[f64]; 4] = [&[0.0, 0.0], &[1.0, 0.0], &[1.0, 1.0], &[0.0, 1.0]];
        let ranks = [0u32, 1, 2, 3];
        let t1 = [p[0], p[1], p[2]];
        let t2 = [p[0], p[2], p[3]];
        let in_t1 = insphere_perturbed(&t1, &[ranks[0], ranks[1], ranks[2]], p[3], ranks[3]);
        let in_t2 = insphere_perturbed(&t2, &[ranks[0], ranks[2], ranks[3]], p[1], ranks[1]);
        // Diagonal (0,2) is Delaunay iff neither opposite vertex conflicts; the other diagonal (1,3) is
        // Delaunay iff both do not conflict with theirs. Exactly one diagonal wins.
        let t3 = [p[0], p[1], p[3]];
        let t4 = [p[1], p[2], p[3]];
        let in_t3 = insphere_perturbed(&t3, &[ranks[0], ranks[1], ranks[3]], p[2], ranks[2]);
        let in_t4 = insphere_perturbed(&t4, &[ranks[1], ranks[2], ranks[3]], p[0], ranks[0]);
        assert_eq!(in_t1, in_t2);
        assert_eq!(in_t3, in_t4);
        assert_ne!(in_t1, in_t3);
    }
}
