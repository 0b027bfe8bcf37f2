"""SplitMix64 and the benchmark inputs, shared bit-for-bit with the Rust benchmarks.

The Rust benches (benches/interp.rs) and the scipy reference (benches/scipy_reference.py)
must time *identical* inputs, so both sides generate them from this specification:

    state: u64 = seed
    next():    state = state + 0x9E3779B97F4A7C15                 (mod 2**64)
               z = state
               z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9          (mod 2**64)
               z = (z ^ (z >> 27)) * 0x94D049BB133111EB          (mod 2**64)
               return z ^ (z >> 31)
    uniform(): (next() >> 11) * 2**-53                            (a float64 in [0, 1))

Build set (d, N): seed = 1000*d + N; N*d uniforms, row-major: coordinate c of point i is
the (i*d + c)-th draw.

Query batch for set (d, N): seed = 7_000_000 + 1000*d + N; M queries (10_000 in the
benches). Per query, in this order: d+1 indices `next() % N`, then d+1 weights
`uniform() + 1e-3`. With s = ((w_0 + w_1) + w_2) + ... + w_d (left to right, float64),
the normalised weights are w_j / s, and coordinate c of the query is
((w_0/s)*p[idx_0][c] + (w_1/s)*p[idx_1][c]) + ... + (w_d/s)*p[idx_d][c], summed in index
order j = 0..d with plain float64 multiply and add (no fused multiply-add). Every query
is a convex combination of sample points, so it lies inside the convex hull.

Note: seed 1000*d + N is not injective: (d=2, N=2000) and (d=3, N=1000) both use seed
4000 (and so do their query batches), so those two sets share their first 3000 draws.

Run `python3 benches/splitmix.py` to print test vectors for checking another
implementation. Standard library only.
"""

MASK64 = (1 << 64) - 1
GOLDEN_GAMMA = 0x9E3779B97F4A7C15
DEFAULT_QUERIES = 10_000


class SplitMix64:
    """The SplitMix64 generator (Steele, Lea, Flood 2014; constants as in Vigna's splitmix64.c)."""

    __slots__ = ("state",)

    def __init__(self, seed: int):
        self.state = seed & MASK64

    def next(self) -> int:
        """Return the next 64-bit output as a Python int in [0, 2**64)."""
        self.state = (self.state + GOLDEN_GAMMA) & MASK64
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & MASK64
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & MASK64
        return z ^ (z >> 31)

    def uniform(self) -> float:
        """Return a float64 in [0, 1): the top 53 bits of next() times 2**-53 (exact)."""
        return (self.next() >> 11) * 2.0**-53


def build_seed(d: int, n: int) -> int:
    """Seed of the build set (d, n)."""
    return 1000 * d + n


def query_seed(d: int, n: int) -> int:
    """Seed of the query batch for the build set (d, n)."""
    return 7_000_000 + 1000 * d + n


def build_points(d: int, n: int) -> list[list[float]]:
    """The build set (d, n): n points in [0, 1)^d as a list of n lists of d floats."""
    rng = SplitMix64(build_seed(d, n))
    return [[rng.uniform() for _ in range(d)] for _ in range(n)]


def query_batch(d: int, n: int, m: int = DEFAULT_QUERIES, points=None) -> list[list[float]]:
    """The m queries for the build set (d, n) as a list of m lists of d floats.

    `points` may be passed to avoid regenerating the build set; it must be build_points(d, n).
    """
    if points is None:
        points = build_points(d, n)
    if len(points) != n:
        raise ValueError(f"expected {n} points, got {len(points)}")
    rng = SplitMix64(query_seed(d, n))
    k = d + 1
    queries = []
    for _ in range(m):
        idx = [rng.next() % n for _ in range(k)]
        w = [rng.uniform() + 1e-3 for _ in range(k)]
        s = 0.0
        for wj in w:
            s += wj
        w = [wj / s for wj in w]
        q = [0.0] * d
        for j in range(k):
            p = points[idx[j]]
            wj = w[j]
            for c in range(d):
                q[c] += wj * p[c]
        queries.append(q)
    return queries


def _main() -> None:
    import math

    rng = SplitMix64(1)
    print("seed 1, next():   ", [rng.next() for _ in range(3)])
    rng = SplitMix64(1)
    print("seed 1, uniform():", [repr(rng.uniform()) for _ in range(3)])
    rng = SplitMix64(1234567)
    print("seed 1234567, next():", [rng.next() for _ in range(3)])
    for d, n in [(2, 10), (6, 200)]:
        pts = build_points(d, n)
        qs = query_batch(d, n, points=pts)
        print(f"set (d={d}, N={n}): point[0] = {pts[0]!r}")
        print(f"    query[0] = {qs[0]!r}")
        print(f"    fsum(points) = {math.fsum(x for p in pts for x in p)!r}, "
              f"fsum(queries) = {math.fsum(x for q in qs for x in q)!r}")


if __name__ == "__main__":
    _main()
