#!/usr/bin/env python3
"""Writes what a posespace binary exports for the demo and seeded random regions, for a byte-for-byte
comparison of two builds of the engine (the triangulation must not change when its predicates get
faster).

    python3 benches/export_identity.py --binary OLD/posespace --out /tmp/before
    python3 benches/export_identity.py --binary NEW/posespace --out /tmp/after
    diff -r /tmp/before /tmp/after && echo identical

For each project it writes `posespace export` (every region's setup: vertices, simplices, hull facets)
and, for the random regions, `posespace weights` at seeded queries inside and outside the box.
"""

import argparse
import json
import os
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from splitmix import SplitMix64  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
DEMO = os.path.join(HERE, "..", "assets", "demo_arm.project.json")
CHANNELS = [("shoulder", "rotate_x"), ("shoulder", "rotate_y"), ("shoulder", "rotate_z"),
            ("elbow", "rotate_x"), ("elbow", "rotate_y"), ("elbow", "rotate_z")]


def dofs(d):
    return [{"name": f"q{c}", "joint": j, "channel": ch, "min": -90.0, "max": 90.0, "default": 0.0}
            for c, (j, ch) in enumerate(CHANNELS[:d])]


def random_poses(d, n, seed):
    rng = SplitMix64(seed)
    return [[round(-90.0 + 180.0 * rng.uniform(), 6) for _ in range(d)] for _ in range(n)]


def lattice_poses(d, side):
    out = []
    for i in range(side ** d):
        p, r = [], i
        for _ in range(d):
            p.append(-90.0 + 180.0 * (r % side) / (side - 1))
            r //= side
        out.append(p)
    return out


def region(name, d, poses, mode):
    extrapolation = {"mode": mode}
    if mode == "fade":
        extrapolation["radius"] = 0.25
    return {
        "name": name,
        "dofs": dofs(d),
        "poses": [{"name": f"p{i}", "values": v} for i, v in enumerate(poses)],
        "settings": {"extrapolation": extrapolation, "rest_pose": "p0"},
    }


def run(cmd):
    done = subprocess.run(cmd, capture_output=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}): {done.stderr.decode()}")
    return done.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    run([args.binary, "export", DEMO, "--out", os.path.join(args.out, "demo.setup.json")])
    with open(DEMO) as f:
        demo = json.load(f)
    sets = []
    for d in range(2, 7):
        for n in (10, 40, 120):
            sets.append((f"random_d{d}_n{n}", d, random_poses(d, n, 1000 * d + n), "clamp"))
    for d, side in ((2, 5), (3, 3), (4, 3)):
        poses = lattice_poses(d, side)
        # The centre first, so that the rest pose is inside for radial.
        poses.sort(key=lambda p: sum(x * x for x in p))
        sets.append((f"lattice_d{d}_s{side}", d, poses, "radial"))
    for name, d, poses, mode in sets:
        project = dict(demo)
        project["regions"] = [region(name, d, poses, mode)]
        path = os.path.join(args.out, f"{name}.project.json")
        with open(path, "w") as f:
            json.dump(project, f)
        run([args.binary, "export", path, "--out", os.path.join(args.out, f"{name}.setup.json")])
        samples = os.path.join(args.out, f"{name}.samples.csv")
        with open(samples, "w") as f:
            f.write("name," + ",".join(f"q{c}" for c in range(d)) + "\n")
            for i, p in enumerate(poses):
                f.write(f"p{i}," + ",".join(repr(x) for x in p) + "\n")
        queries = os.path.join(args.out, f"{name}.queries.csv")
        rng = SplitMix64(7 + d)
        with open(queries, "w") as f:
            f.write(",".join(f"q{c}" for c in range(d)) + "\n")
            for _ in range(300):
                f.write(",".join(repr(-120.0 + 240.0 * rng.uniform()) for _ in range(d)) + "\n")
        extra = ["--extrapolation", mode] + (["--rest", "p0"] if mode == "radial" else [])
        weights = run([args.binary, "weights", "--samples", samples, "--queries", queries] + extra)
        with open(os.path.join(args.out, f"{name}.weights.csv"), "wb") as f:
            f.write(weights)


if __name__ == "__main__":
    main()
