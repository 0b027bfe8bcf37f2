//! What a located pose's weights are made of, and the short way to finish them in the common case.
//!
//! A query lands in a simplex (inside the hull, or on it when clamped) and its barycentric coordinates
//! are spread over the simplex's vertices, possibly scaled and with the rest of the weight on the rest
//! pose ([`Blend`]). In general the contributions go through a [`Row`](super::weights::Row): a
//! virtual vertex (a co-spherical cell's centroid) shares its weight with the cell's samples, so a
//! sample may repeat and the row is sorted and merged. A pose inside a simplex of real samples at full
//! weight, nearly every query of a drag or a batch, needs none of that: [`Blend::plain_entries`]
//! lists its at most nine vertices in the order the build sorted them in once ([`slot_orders`], a
//! branch-free network per simplex) and finishes them with the same arithmetic, so the bits are
//! those of the row.

use super::complex::Complex;
use super::locate::{Landing, MAX_DIM};
use super::network::odd_even_sort;
use super::weights::divide_by_total;

/// A located pose's weights before they are finished: `scale` times the landing's barycentric
/// coordinates on its simplex's vertices, and `rest`'s share on the rest pose.
pub(super) struct Blend {
    /// Where the pose landed (the simplex and its barycentric coordinates).
    pub landing: Landing,
    /// The factor on the landing's coordinates (1, or `1 - fade` fading to the rest pose).
    pub scale: f64,
    /// The rest pose and its weight, when the pose fades to it.
    pub rest: Option<(u32, f64)>,
}

impl Blend {
    /// A blend that is the landing alone at full weight.
    pub fn full(landing: Landing) -> Self {
        Self {
            landing,
            scale: 1.0,
            rest: None,
        }
    }

    /// Reports the `(sample, weight)` contributions, unsorted and possibly repeating a sample.
    pub fn emit(&self, complex: &Complex, emit: &mut impl FnMut(u32, f64)) {
        if self.scale > 0.0 {
            let verts = complex.simplex(self.landing.simplex as usize);
            for (j, &v) in verts.iter().enumerate() {
                let b = self.landing.bary[j] * self.scale;
                if b > 0.0 {
                    complex.spread(v, b, emit);
                }
            }
        }
        if let Some((rest, weight)) = self.rest {
            emit(rest, weight);
        }
    }

    /// The finished weights, sorted by sample, written to the front of `out` (at least `k + 1`
    /// long), when the blend is one simplex of real samples at full weight whose coordinates are a
    /// partition of unity; their count. `None` for anything else, which takes the general row.
    ///
    /// The same bits as [`Row::finish`](super::weights::Row::finish) of [`Self::emit`]'s row: the
    /// samples are distinct, so sorting by `(sample, slot)` is the row's stable sort, nothing merges,
    /// the positive coordinates are kept and summed in sample order, and divided by their sum unless
    /// it is exactly 1.
    #[inline]
    pub fn plain_entries(&self, complex: &Complex, out: &mut [(usize, f64)]) -> Option<usize> {
        match complex.dim + 1 {
            2 => self.plain_entries_n::<2>(complex, out),
            3 => self.plain_entries_n::<3>(complex, out),
            4 => self.plain_entries_n::<4>(complex, out),
            5 => self.plain_entries_n::<5>(complex, out),
            6 => self.plain_entries_n::<6>(complex, out),
            7 => self.plain_entries_n::<7>(complex, out),
            8 => self.plain_entries_n::<8>(complex, out),
            9 => self.plain_entries_n::<9>(complex, out),
            _ => None,
        }
    }

    /// [`Self::plain_entries`] for simplices of `W` vertices known at compile time: fixed-length
    /// arrays (no bounds check per vertex), and the partition check without a branch per vertex
    /// (adding a zero changes no bit).
    #[inline(always)]
    pub(super) fn plain_entries_n<const W: usize>(
        &self,
        complex: &Complex,
        out: &mut [(usize, f64)],
    ) -> Option<usize> {
        if self.scale != 1.0 || self.rest.is_some() {
            return None;
        }
        let s = self.landing.simplex as usize;
        let verts: &[u32; W] = complex.simplex(s).first_chunk::<W>()?;
        let bary: &[f64; W] = self.landing.bary.first_chunk::<W>()?;
        let order = *complex.slot_order.get(s)?;
        let out: &mut [(usize, f64); W] = out.first_chunk_mut::<W>()?;
        // The largest vertex comes last in the order: the simplex has a virtual vertex if it is one.
        let last = (order >> (4 * (W - 1))) as usize & 15;
        if verts
            .get(last)
            .is_none_or(|&v| v as usize >= complex.n_samples)
        {
            return None;
        }
        // The row's own check, unless the landing is certainly a partition already
        // (`Landing::partition`).
        if !self.landing.partition && !passes_partition_check(bary) {
            return None;
        }
        let mut kept = 0;
        // The kept coordinates' sum in the order they are written: `rescale_to_one`'s sum.
        let mut total = 0.0;
        for i in 0..W {
            let slot = (order >> (4 * i)) as usize & 15;
            let (Some(&v), Some(&b)) = (verts.get(slot), bary.get(slot)) else {
                return None;
            };
            // A branch, not a count of the comparison: it is nearly always taken, and a count would
            // put the comparison on the path to every later entry's address.
            if b > 0.0 {
                if let Some(entry) = out.get_mut(kept) {
                    *entry = (v as usize, b);
                }
                kept += 1;
                total += b;
            }
        }
        divide_by_total(out.get_mut(..kept)?, total);
        Some(kept)
    }
}

/// The row's own check of a plain blend's coordinates: `is_partition` of the positive ones, in slot
/// order, without a branch per coordinate (adding a zero changes no bit). A positive coordinate is
/// finite and at most 1 when it is at most `1 + 1e-9`.
#[inline(always)]
pub(super) fn passes_partition_check(bary: &[f64]) -> bool {
    let mut total = 0.0;
    let mut in_range = true;
    for &b in bary {
        let positive = b > 0.0;
        in_range &= !positive | (b <= 1.0 + 1e-9);
        total += if positive { b } else { 0.0 };
    }
    in_range && (total - 1.0).abs() <= 1e-9
}

/// Per simplex (`w` vertex ids each), its slots in increasing order of vertex id, four bits each with
/// the smallest vertex's slot in the low bits: the order in which a plain blend lists its samples
/// (the row's sort by `(sample, slot)`), computed once per build so that a query sorts nothing.
pub(super) fn slot_orders(simplices: &[u32], w: usize) -> Vec<u64> {
    match w {
        0 | 1 => slot_orders_n::<1>(simplices),
        2 => slot_orders_n::<2>(simplices),
        3 => slot_orders_n::<3>(simplices),
        4 => slot_orders_n::<4>(simplices),
        5 => slot_orders_n::<5>(simplices),
        6 => slot_orders_n::<6>(simplices),
        7 => slot_orders_n::<7>(simplices),
        8 => slot_orders_n::<8>(simplices),
        _ => slot_orders_n::<9>(simplices),
    }
}

fn slot_orders_n<const N: usize>(simplices: &[u32]) -> Vec<u64> {
    simplices
        .chunks_exact(N)
        .map(|verts| {
            let sorted = sorted_slots_n::<N>(verts);
            sorted[..N]
                .iter()
                .enumerate()
                .fold(0u64, |order, (i, &key)| order | ((key & 15) << (4 * i)))
        })
        .collect()
}

/// The keys `(vertex << 4) | slot` of a simplex's (at most nine) vertices, sorted; unused keys at the
/// end are `u64::MAX`. A const-generic network per vertex count, so the keys stay in registers.
#[cfg(test)]
fn sorted_slots(verts: &[u32]) -> [u64; MAX_DIM + 1] {
    match verts.len() {
        0 | 1 => sorted_slots_n::<1>(verts),
        2 => sorted_slots_n::<2>(verts),
        3 => sorted_slots_n::<3>(verts),
        4 => sorted_slots_n::<4>(verts),
        5 => sorted_slots_n::<5>(verts),
        6 => sorted_slots_n::<6>(verts),
        7 => sorted_slots_n::<7>(verts),
        8 => sorted_slots_n::<8>(verts),
        _ => sorted_slots_n::<9>(verts),
    }
}

#[inline]
fn sorted_slots_n<const N: usize>(verts: &[u32]) -> [u64; MAX_DIM + 1] {
    let mut keys = [u64::MAX; N];
    for (slot, (key, &v)) in keys.iter_mut().zip(verts).enumerate() {
        *key = (u64::from(v) << 4) | slot as u64;
    }
    odd_even_sort(&mut keys);
    let mut out = [u64::MAX; MAX_DIM + 1];
    out[..N].copy_from_slice(&keys);
    out
}

#[cfg(test)]
#[allow(clippy::unwrap_used, clippy::expect_used)]
mod tests {
    use super::{slot_orders, sorted_slots};
    use crate::interp::random::SplitMix64;
    use crate::interp::weights::{Row, Weights};
    use crate::interp::{BuildOptions, Extrapolation, Locator, PoseSpace};

    /// Evaluates `u` both ways: the plain path (if it takes the blend) and the general row. Returns
    /// whether the plain path took it; asserts the two agree bit for bit where it did.
    fn plain_matches_row(space: &PoseSpace, u: &[f64], locator: &mut Locator) -> bool {
        let complex = space.complex().unwrap();
        let (blend, _) = space.blend(complex, u, locator);
        let mut row = Row::default();
        blend.emit(complex, &mut |s, w| row.push(s, w));
        let from_row = Weights::from_row(&mut row);
        let mut plain = Weights::default();
        if !plain.finish_plain(&blend, complex) {
            assert!(plain.is_empty(), "a refused blend leaves the weights empty");
            return false;
        }
        let bits = |w: &Weights| -> Vec<(usize, u64)> {
            w.entries().iter().map(|&(s, x)| (s, x.to_bits())).collect()
        };
        assert_eq!(bits(&plain), bits(&from_row), "at {u:?}");
        true
    }

    #[test]
    fn the_plain_path_gives_the_rows_bits_inside_and_clamped_and_refuses_the_rest() {
        let mut rng = SplitMix64::new(11);
        for d in 2..=6 {
            let points: Vec<Vec<f64>> = (0..12 * d)
                .map(|_| (0..d).map(|_| rng.uniform()).collect())
                .collect();
            for extrapolation in [Extrapolation::Clamp, Extrapolation::Fade { radius: 0.5 }] {
                let options = BuildOptions {
                    ranges: Some(vec![(0.0, 1.0); d]),
                    extrapolation,
                    rest: Some(0),
                };
                let space = PoseSpace::build(&points, &options).unwrap();
                let mut locator = Locator::default();
                let (mut inside, mut outside_plain, mut refused) = (0, 0, 0);
                for i in 0..400 {
                    // Half near the middle (inside), half over a box wider than the samples'.
                    let (low, width) = if i % 2 == 0 { (0.35, 0.3) } else { (-0.3, 1.6) };
                    let u: Vec<f64> = (0..d).map(|_| low + width * rng.uniform()).collect();
                    let took = plain_matches_row(&space, &u, &mut locator);
                    let is_inside = matches!(
                        space.locate_normalized(&u, &mut Locator::default()),
                        crate::interp::Location::Inside { .. }
                    );
                    match (took, is_inside) {
                        (true, true) => inside += 1,
                        (true, false) => outside_plain += 1,
                        (false, true) => {
                            panic!("an inside pose of random samples refused at {u:?}")
                        }
                        (false, false) => refused += 1,
                    }
                }
                assert!(inside > 20, "d = {d}: {inside} inside");
                match extrapolation {
                    // Clamped to the hull: one simplex at full weight, the plain path's.
                    Extrapolation::Clamp => assert!(refused == 0 && outside_plain > 20),
                    // Faded to the rest pose: the row's.
                    _ => assert!(outside_plain == 0 && refused > 20),
                }
            }
        }
    }

    #[test]
    fn a_cospherical_cell_takes_the_general_row() {
        // A 4 x 4 lattice: every square is co-spherical and split around a virtual centroid, whose
        // weight the row shares among the square's corners.
        let points: Vec<Vec<f64>> = (0..16)
            .map(|i| vec![(i % 4) as f64, (i / 4) as f64])
            .collect();
        let space = PoseSpace::build(&points, &BuildOptions::default()).unwrap();
        assert!(space.num_virtual_vertices() > 0);
        let mut rng = SplitMix64::new(3);
        let mut locator = Locator::default();
        let mut refused = 0;
        for _ in 0..200 {
            let u = [rng.uniform(), rng.uniform()];
            if !plain_matches_row(&space, &u, &mut locator) {
                refused += 1;
            }
        }
        assert!(refused > 100, "{refused} of 200 refused");
    }

    #[test]
    fn the_slot_orders_list_every_simplex_by_vertex_then_slot() {
        let mut rng = SplitMix64::new(5);
        for w in 1..=9 {
            let simplices: Vec<u32> = (0..300 * w).map(|_| (rng.next_u64() % 50) as u32).collect();
            let orders = slot_orders(&simplices, w);
            assert_eq!(orders.len(), 300);
            for (verts, &order) in simplices.chunks_exact(w).zip(&orders) {
                let mut expected: Vec<(u32, usize)> = verts
                    .iter()
                    .enumerate()
                    .map(|(slot, &v)| (v, slot))
                    .collect();
                expected.sort_unstable();
                let listed: Vec<(u32, usize)> = (0..w)
                    .map(|i| {
                        let slot = (order >> (4 * i)) as usize & 15;
                        (verts[slot], slot)
                    })
                    .collect();
                assert_eq!(listed, expected, "w = {w}");
                assert_eq!(order >> (4 * w), 0, "w = {w}: no bits past the last slot");
            }
        }
    }

    #[test]
    fn odd_even_transposition_sorts_every_short_permutation_like_the_standard_sort() {
        let mut rng = SplitMix64::new(7);
        for n in 0..=9 {
            for _ in 0..500 {
                let verts: Vec<u32> = (0..n).map(|_| (rng.next_u64() % 40) as u32).collect();
                let mut expected: Vec<u64> = verts
                    .iter()
                    .enumerate()
                    .map(|(slot, &v)| (u64::from(v) << 4) | slot as u64)
                    .collect();
                expected.sort_unstable();
                let sorted = sorted_slots(&verts);
                assert_eq!(sorted[..n], expected[..], "n = {n}");
                assert!(sorted[n.max(1)..].iter().all(|&k| k == u64::MAX), "n = {n}");
            }
        }
    }
}
