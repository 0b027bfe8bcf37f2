//! Branch-free sorting of a handful of keys: the vertex ids of one simplex, a cell's few members.
//!
//! Slot and vertex orders within a simplex are as good as random, so a comparison sort's branches
//! mispredict on most of its steps; the build sorts thousands of such short lists.

/// Sorts `keys` with odd-even transposition: `N` rounds of compare-exchanges of neighbours, each a
/// minimum and a maximum, so no branch depends on the keys.
#[inline(always)]
pub(super) fn odd_even_sort<T: Ord + Copy, const N: usize>(keys: &mut [T; N]) {
    for round in 0..N {
        let mut i = round & 1;
        while i + 1 < N {
            let (a, b) = (keys[i], keys[i + 1]);
            keys[i] = a.min(b);
            keys[i + 1] = a.max(b);
            i += 2;
        }
    }
}

/// Sorts `ids` in increasing order: by [`odd_even_sort`] for the lengths of a simplex (2 to 9 ids),
/// by `sort_unstable` otherwise.
pub(super) fn sort_ids(ids: &mut [u32]) {
    fn network<const N: usize>(ids: &mut [u32]) {
        match ids.first_chunk_mut::<N>() {
            Some(keys) => odd_even_sort(keys),
            None => ids.sort_unstable(),
        }
    }
    match ids.len() {
        2 => network::<2>(ids),
        3 => network::<3>(ids),
        4 => network::<4>(ids),
        5 => network::<5>(ids),
        6 => network::<6>(ids),
        7 => network::<7>(ids),
        8 => network::<8>(ids),
        9 => network::<9>(ids),
        _ => ids.sort_unstable(),
    }
}

#[cfg(test)]
mod tests {
    use super::sort_ids;
    use crate::interp::random::SplitMix64;

    #[test]
    fn short_lists_sort_like_sort_unstable() {
        let mut rng = SplitMix64::new(0x5EED);
        for len in 0..=12 {
            for _ in 0..200 {
                // Small ids, so that repeats occur as well.
                let mut ids: Vec<u32> = (0..len).map(|_| (rng.next_u64() % 16) as u32).collect();
                let mut expected = ids.clone();
                expected.sort_unstable();
                sort_ids(&mut ids);
                assert_eq!(ids, expected, "length {len}");
            }
        }
    }
}
