//! Splitting per-simplex work of a build over the cores.
//!
//! The affine maps and the co-spherical screen of a large triangulation are independent per simplex,
//! so each core takes one contiguous share and computes exactly what one thread would: the results are
//! bit for bit the same on any number of cores. Small builds stay on the calling thread, where a spawn
//! (tens of microseconds) would cost more than it saves.
//!
//! Scoped threads, not rayon's pool as a batch uses: its idle workers spin for a while after a share,
//! and on two cores that took time from the build's serial steps that follow (a build at d = 6, N = 50
//! ran 1.10 of the time, 8 alternated pairs).

/// Fewest items worth a second thread: 4,096 simplices take about 0.2 ms (d = 3) to 1 ms (d = 6) in
/// [`super::complex::affine_maps`], against tens of microseconds to spawn.
pub(crate) const MIN_PARALLEL_ITEMS: usize = 4096;

/// How many threads a job of `items` items gets (1 below [`MIN_PARALLEL_ITEMS`]).
pub(crate) fn threads_for(items: usize) -> usize {
    if items < MIN_PARALLEL_ITEMS {
        return 1;
    }
    cores().min(items / (MIN_PARALLEL_ITEMS / 2)).max(1)
}

/// The cores this process may use, asked once: `available_parallelism` reads the cgroup's CPU quota
/// from files on Linux, 40 µs a call on the 2-core VM, about a tenth of a small batch.
pub(crate) fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, |n| n.get()))
}

/// Fills `out`, `stride` values per item, by calling `fill(first_item, share)` on contiguous shares,
/// one per thread; the calling thread takes the first.
pub(crate) fn fill_chunks<T, F>(out: &mut [T], stride: usize, fill: F)
where
    T: Send,
    F: Fn(usize, &mut [T]) + Sync,
{
    // [`fill_chunks2`] with a second output of nothing per item (a `Vec<()>` allocates nothing).
    let mut nothing = vec![(); out.len() / stride.max(1)];
    fill_chunks2(out, stride, &mut nothing, 1, |first, share, _| {
        fill(first, share)
    });
}

/// [`fill_chunks`] for two outputs of the same items at once, `stride_a` values per item in `a` and
/// `stride_b` in `b`: `fill(first_item, share_a, share_b)` gets the same items' shares of both, so a
/// step that needs the first output of its items can follow on the same core without a second start.
/// Outputs of different item counts are filled on the calling thread in one call.
pub(crate) fn fill_chunks2<A, B, F>(
    a: &mut [A],
    stride_a: usize,
    b: &mut [B],
    stride_b: usize,
    fill: F,
) where
    A: Send,
    B: Send,
    F: Fn(usize, &mut [A], &mut [B]) + Sync,
{
    let items = a.len() / stride_a.max(1);
    let threads = threads_for(items);
    if threads <= 1 || b.len() / stride_b.max(1) != items {
        fill(0, a, b);
        return;
    }
    let per = items.div_ceil(threads);
    let fill = &fill;
    std::thread::scope(|scope| {
        let mut shares = a
            .chunks_mut(per * stride_a)
            .zip(b.chunks_mut(per * stride_b))
            .enumerate();
        let head = shares.next();
        for (i, (share_a, share_b)) in shares {
            scope.spawn(move || fill(i * per, share_a, share_b));
        }
        if let Some((_, (share_a, share_b))) = head {
            fill(0, share_a, share_b);
        }
    });
}

/// Runs `a` and `b`, on two threads when `concurrently` (and a second core exists), and returns both
/// results; a panic in either is passed on as it was.
///
/// For independent steps of a large build that each take one core: the start grid beside the hull.
pub(crate) fn join<A, B, RA, RB>(concurrently: bool, a: A, b: B) -> (RA, RB)
where
    A: FnOnce() -> RA + Send,
    B: FnOnce() -> RB,
    RA: Send,
{
    if !concurrently || threads_for(MIN_PARALLEL_ITEMS) <= 1 {
        let ra = a();
        return (ra, b());
    }
    std::thread::scope(|scope| {
        let handle = scope.spawn(a);
        let rb = b();
        let ra = handle
            .join()
            .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
        (ra, rb)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn join_returns_both_results_either_way() {
        for concurrently in [false, true] {
            let data: Vec<u64> = (0..1000).collect();
            let (sum, max) = join(
                concurrently,
                || data.iter().sum::<u64>(),
                || data.iter().copied().max(),
            );
            assert_eq!(
                (sum, max),
                (499_500, Some(999)),
                "concurrently: {concurrently}"
            );
        }
    }

    #[test]
    fn a_panic_on_the_second_thread_reaches_the_caller() {
        let caught = std::panic::catch_unwind(|| {
            join(true, || -> u32 { panic!("grid") }, || 1u32);
        });
        let message = caught
            .err()
            .and_then(|p| p.downcast_ref::<&str>().map(|s| s.to_string()));
        assert_eq!(message.as_deref(), Some("grid"));
    }

    #[test]
    fn both_outputs_get_the_same_items_shares() {
        for items in [0, 1, 100, MIN_PARALLEL_ITEMS, 3 * MIN_PARALLEL_ITEMS + 7] {
            let mut a = vec![0usize; items * 3];
            let mut b = vec![0usize; items];
            fill_chunks2(&mut a, 3, &mut b, 1, |first, share_a, share_b| {
                assert_eq!(share_a.len(), share_b.len() * 3, "{items} items");
                for (j, v) in share_a.iter_mut().enumerate() {
                    *v = first * 3 + j + 1;
                }
                for (j, v) in share_b.iter_mut().enumerate() {
                    *v = first + j + 1;
                }
            });
            assert!(
                a.iter().enumerate().all(|(i, &v)| v == i + 1),
                "{items} items"
            );
            assert!(
                b.iter().enumerate().all(|(i, &v)| v == i + 1),
                "{items} items"
            );
        }
    }

    #[test]
    fn every_item_is_filled_once_in_order() {
        for items in [0, 1, 100, MIN_PARALLEL_ITEMS, 3 * MIN_PARALLEL_ITEMS + 7] {
            let mut out = vec![0usize; items * 3];
            fill_chunks(&mut out, 3, |first, share| {
                for (j, v) in share.iter_mut().enumerate() {
                    *v = first * 3 + j + 1;
                }
            });
            assert!(
                out.iter().enumerate().all(|(i, &v)| v == i + 1),
                "{items} items"
            );
        }
    }
}
