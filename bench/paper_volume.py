#!/usr/bin/python3
# SPDX-License-Identifier: GPL-3.0-or-later
"""The paper's concave-hull volume ([PM18] §5) in Python/SciPy: the peer of exofit's C++.

Delaunay tetrahedra (Qhull through scipy.spatial.Delaunay), keep those whose circumsphere
radius is at most R, sum their volumes, and count the faces no two kept tetrahedra share
(the boundary surface). Reads a cloud as raw little-endian float64 x y z triples (.f64) or as
text (x y z per line), lengths in mm.

    /usr/bin/python3 bench/paper_volume.py CLOUD --alpha R_MM [--json]

Prints the volume in mm³ and m³, the kept tetrahedra, the boundary faces and the timings.
"""
import argparse
import json
import sys
import time

import numpy as np
from scipy.spatial import Delaunay


def read_cloud(path):
    if path.endswith(".f64"):
        return np.fromfile(path, dtype="<f8").reshape(-1, 3)
    return np.loadtxt(path, usecols=(0, 1, 2), comments="#", delimiter=None)


def circumradius_squared(p):
    """Squared circumradius and volume of every tetrahedron p[:, 0..3, :] (n×4×3)."""
    a = p[:, 1] - p[:, 0]
    b = p[:, 2] - p[:, 0]
    c = p[:, 3] - p[:, 0]
    bxc = np.cross(b, c)
    det = (a * bxc).sum(1)  # 6 × signed volume
    # Circumcentre relative to p0: (|a|² b×c + |b|² c×a + |c|² a×b) / (2 a·(b×c)).
    num = ((a * a).sum(1)[:, None] * bxc + (b * b).sum(1)[:, None] * np.cross(c, a)
           + (c * c).sum(1)[:, None] * np.cross(a, b))
    with np.errstate(divide="ignore", invalid="ignore"):
        x = num / (2.0 * det)[:, None]
        r2 = (x * x).sum(1)
    r2[~np.isfinite(r2)] = np.inf
    return r2, np.abs(det) / 6.0


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    ap.add_argument("cloud")
    ap.add_argument("--alpha", type=float, required=True, help="R in mm")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args()

    t0 = time.perf_counter()
    c0 = time.process_time()
    points = np.unique(read_cloud(args.cloud), axis=0)
    t1 = time.perf_counter()
    tri = Delaunay(points)
    t2 = time.perf_counter()
    cells = points[tri.simplices]
    r2, volume = circumradius_squared(cells)
    kept = r2 <= args.alpha * args.alpha
    total = float(volume[kept].sum())
    # Boundary: faces of kept tetrahedra that appear once.
    s = tri.simplices[kept]
    faces = np.concatenate([s[:, [1, 2, 3]], s[:, [0, 2, 3]], s[:, [0, 1, 3]], s[:, [0, 1, 2]]])
    faces.sort(axis=1)
    n = np.int64(points.shape[0])
    keys = (faces[:, 0].astype(np.int64) * n + faces[:, 1]) * n + faces[:, 2]  # n³ < 2⁶³
    _, counts = np.unique(keys, return_counts=True)
    boundary = int((counts == 1).sum())
    t3 = time.perf_counter()
    c3 = time.process_time()
    result = {
        "points": int(points.shape[0]),
        "alpha_radius_mm": args.alpha,
        "volume_mm3": total,
        "volume_m3": total * 1e-9,
        "cells": int(s.shape[0]),
        "all_cells": int(tri.simplices.shape[0]),
        "boundary_faces": boundary,
        "read_s": t1 - t0,
        "delaunay_s": t2 - t1,
        "filter_s": t3 - t2,
        "total_s": t3 - t1,
        "cpu_s": c3 - c0,
    }
    if args.json:
        print(json.dumps(result))
    else:
        for k, v in result.items():
            print(f"{k}: {v}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
