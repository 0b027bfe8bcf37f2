"""Time scipy's Delaunay triangulation and barycentric point location on the bench inputs.

Reference numbers for the Rust benchmarks (benches/interp.rs): both sides generate the same
inputs with SplitMix64 (benches/splitmix.py), so the timings compare like with like.

Measured:
  * build: `scipy.spatial.Delaunay(points)` with default options, d = 2..6 x N = 10, 50,
    200, 1000; median wall time of R repeats, plus the simplex count. The lazily computed
    `tri.transform` (the per-simplex affine maps that barycentric coordinates need) is not
    part of the build time; its first computation is reported separately as `transform_s`.
  * query_batch: for M = 10_000 queries, `s = tri.find_simplex(Q)`, then barycentric
    coordinates from `tri.transform[s]` (vectorised; the formula LinearNDInterpolator
    uses). Total and per-query time (total / M), median of R repeats, with the two halves
    (find_simplex, barycentric) also timed on their own.
  * single_query: one Python-level call per query (find_simplex on one point, then its
    barycentric coordinates), median over 1000 calls; this is dominated by call overhead.

The load averages at the start and end are recorded: other work on the machine skews the
numbers (Qhull is single-threaded, but it still competes for the cores).

Writes benches/results/scipy.json (path overridable with --out) and prints a markdown table.
Run from anywhere: `python3 benches/scipy_reference.py`. Needs numpy and scipy.
"""

import argparse
import gc
import json
import math
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy
import scipy.spatial

sys.dont_write_bytecode = True  # keep __pycache__ out of the source tree
sys.path.insert(0, str(Path(__file__).resolve().parent))
import splitmix  # noqa: E402

BUILD_DIMS = [2, 3, 4, 5, 6]
BUILD_SIZES = [10, 50, 200, 1000]
QUERY_SETS = [(2, 10), (2, 50), (2, 200), (2, 1000), (2, 2000), (3, 200), (4, 200), (6, 50), (6, 200)]
SINGLE_SETS = [(2, 10), (6, 200)]
M = splitmix.DEFAULT_QUERIES
SINGLE_CALLS = 1000


def build_repeats(d: int, n: int) -> int:
    """Repeats for timing one build: 7 for the quick ones, fewer for the slow ones."""
    if n <= 200:
        return 7
    return {2: 7, 3: 7, 4: 5, 5: 3, 6: 2}[d]


def barycentric(tri, s, q):
    """Barycentric coordinates (M x (d+1)) of queries q in simplices s, as LinearNDInterpolator."""
    d = q.shape[1]
    t = tri.transform[s]
    b = np.einsum("ijk,ik->ij", t[:, :d, :], q - t[:, d, :])
    return np.concatenate([b, 1.0 - b.sum(axis=1, keepdims=True)], axis=1)


def timed(fn, repeats):
    """Run fn `repeats` times; return (list of wall times in s, last result)."""
    times, result = [], None
    for _ in range(repeats):
        gc.collect()
        t0 = time.perf_counter()
        result = fn()
        times.append(time.perf_counter() - t0)
    return times, result


def machine_info():
    cpu = None
    try:
        with open("/proc/cpuinfo") as f:
            for line in f:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    try:
        usable = len(os.sched_getaffinity(0))
    except AttributeError:
        usable = os.cpu_count()
    return {
        "cpu_model": cpu or platform.processor() or "unknown",
        "cpu_count": os.cpu_count(),
        "usable_cores": usable,
        "platform": platform.platform(),
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": scipy.__version__,
    }


def checksums(points, queries):
    """Order-independent sums (math.fsum, exactly rounded) for checking another generator."""
    return {
        "points_fsum": math.fsum(x for p in points for x in p),
        "queries_fsum": math.fsum(x for q in queries for x in q),
        "first_point": points[0],
        "first_query": queries[0],
    }


def bench_build(log):
    rows = []
    for d in BUILD_DIMS:
        for n in BUILD_SIZES:
            pts = np.array(splitmix.build_points(d, n))
            r = build_repeats(d, n)
            times, tri = timed(lambda: scipy.spatial.Delaunay(pts), r)
            t0 = time.perf_counter()
            tri.transform  # noqa: B018 - computed lazily on first access
            transform_s = time.perf_counter() - t0
            row = {
                "d": d, "n": n, "simplices": int(tri.simplices.shape[0]),
                "coplanar": int(tri.coplanar.shape[0]), "repeats": r,
                "median_s": statistics.median(times), "min_s": min(times), "times_s": times,
                "transform_s": transform_s,
            }
            rows.append(row)
            log(f"build d={d} N={n}: {row['median_s']*1e3:.3f} ms, {row['simplices']} simplices")
    return rows


def bench_query_batch(log):
    rows = []
    for d, n in QUERY_SETS:
        pts_list = splitmix.build_points(d, n)
        q_list = splitmix.query_batch(d, n, M, points=pts_list)
        pts, q = np.array(pts_list), np.array(q_list)
        tri = scipy.spatial.Delaunay(pts)
        tri.transform  # noqa: B018 - exclude the lazy transform computation from the timing
        r = 7

        def full():
            s = tri.find_simplex(q)
            return s, barycentric(tri, s, q)

        times, (s, w) = timed(full, r)
        t_find, _ = timed(lambda: tri.find_simplex(q), r)
        t_bary, _ = timed(lambda: barycentric(tri, s, q), r)
        if (s < 0).any():
            raise RuntimeError(f"(d={d}, N={n}): {(s < 0).sum()} queries outside the hull")
        med = statistics.median(times)
        row = {
            "d": d, "n": n, "m": M, "simplices": int(tri.simplices.shape[0]), "repeats": r,
            "total_median_s": med, "per_query_s": med / M, "times_s": times,
            "find_simplex_median_s": statistics.median(t_find),
            "barycentric_median_s": statistics.median(t_bary),
            "min_weight": float(w.min()),
            "max_abs_weight_sum_error": float(np.abs(w.sum(axis=1) - 1.0).max()),
            "inputs": checksums(pts_list, q_list),
        }
        rows.append(row)
        log(f"query batch d={d} N={n}: {row['per_query_s']*1e9:.1f} ns/query")
    return rows


def bench_single(log):
    rows = []
    for d, n in SINGLE_SETS:
        pts_list = splitmix.build_points(d, n)
        q = np.array(splitmix.query_batch(d, n, M, points=pts_list))
        tri = scipy.spatial.Delaunay(np.array(pts_list))
        transform = tri.transform

        def one(x):
            s = tri.find_simplex(x)
            t = transform[s]
            b = t[:d] @ (x - t[d])
            return np.append(b, 1.0 - b.sum())

        for k in range(50):  # warm-up
            one(q[k])
        gc.collect()
        times = []
        for k in range(SINGLE_CALLS):
            x = q[k]
            t0 = time.perf_counter_ns()
            one(x)
            times.append(time.perf_counter_ns() - t0)
        row = {"d": d, "n": n, "calls": SINGLE_CALLS,
               "median_s": statistics.median(times) * 1e-9, "min_s": min(times) * 1e-9}
        rows.append(row)
        log(f"single query d={d} N={n}: {row['median_s']*1e6:.2f} us/call")
    return rows


def fmt_time(s):
    if s < 1e-6:
        return f"{s*1e9:.1f} ns"
    if s < 1e-3:
        return f"{s*1e6:.2f} µs"
    if s < 1:
        return f"{s*1e3:.2f} ms"
    return f"{s:.2f} s"


def markdown(res):
    out = [f"scipy {res['machine']['scipy']}, numpy {res['machine']['numpy']}, "
           f"Python {res['machine']['python']} on {res['machine']['cpu_model']} "
           f"({res['machine']['usable_cores']} cores)", "",
           "Delaunay build (median wall time; simplex count)", "",
           "| d \\ N | " + " | ".join(str(n) for n in BUILD_SIZES) + " |",
           "|---|" + "---|" * len(BUILD_SIZES)]
    by = {(r["d"], r["n"]): r for r in res["build"]}
    for d in BUILD_DIMS:
        cells = [f"{fmt_time(by[d, n]['median_s'])} ({by[d, n]['simplices']})" for n in BUILD_SIZES]
        out.append(f"| {d} | " + " | ".join(cells) + " |")
    out += ["", f"Batched find_simplex + barycentric, M = {M} queries (per query = total / M)", "",
            "| d | N | simplices | per query | total | find_simplex | barycentric |",
            "|---|---|---|---|---|---|---|"]
    for r in res["query_batch"]:
        out.append(f"| {r['d']} | {r['n']} | {r['simplices']} | {fmt_time(r['per_query_s'])} | "
                   f"{fmt_time(r['total_median_s'])} | {fmt_time(r['find_simplex_median_s'])} | "
                   f"{fmt_time(r['barycentric_median_s'])} |")
    out += ["", f"Single Python call (find_simplex on one point + barycentric), median of "
            f"{SINGLE_CALLS}", "", "| d | N | per call |", "|---|---|---|"]
    for r in res["single_query"]:
        out.append(f"| {r['d']} | {r['n']} | {fmt_time(r['median_s'])} |")
    return "\n".join(out)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path,
                    default=Path(__file__).resolve().parent / "results" / "scipy.json")
    args = ap.parse_args()

    def log(msg):
        print(msg, file=sys.stderr, flush=True)

    started = time.strftime("%Y-%m-%dT%H:%M:%S%z")
    res = {"generator": "benches/scipy_reference.py", "started": started,
           "machine": machine_info(), "loadavg_start": os.getloadavg(), "queries_per_batch": M}
    res["build"] = bench_build(log)
    res["query_batch"] = bench_query_batch(log)
    res["single_query"] = bench_single(log)
    res["loadavg_end"] = os.getloadavg()
    args.out.parent.mkdir(parents=True, exist_ok=True)
    with open(args.out, "w") as f:
        json.dump(res, f, indent=1)
        f.write("\n")
    print(markdown(res))


if __name__ == "__main__":
    main()
