"""Benchmarks of blossom_cagd, every figure measured in this one run.

    python python/benches/bench.py [--quick]

1. Per-call overhead of ``compose`` over the Rust core on a cubic curve into a bicubic
   surface (3-D points): the time of one ``blossom_cagd.compose`` call against the core's
   own time for the same composition, timed natively in a loop inside the extension
   (``_core.tensor_compose_repeat``: the maps read once, composed N times).
2. ``CloughTocher2DInterpolator`` against SciPy's on 10 000 random points of Franke's
   function and 100 000 queries, build and query timed apart, on the default thread count
   and (in a child process with ``RAYON_NUM_THREADS=1``) on one thread.

Prints one JSON object; the figures in docs/PERFORMANCE.md come from it.
"""

import json
import os
import platform
import subprocess
import sys
import time

import numpy as np

import blossom_cagd as bl
from blossom_cagd import _core


def best_of(f, repeat, number):
    """The fastest of ``repeat`` runs of ``number`` calls, per call (seconds)."""
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        for _ in range(number):
            f()
        times.append((time.perf_counter() - t0) / number)
    return min(times), float(np.median(times))


def franke(x, y):
    return (0.75 * np.exp(-((9 * x - 2) ** 2 + (9 * y - 2) ** 2) / 4)
            + 0.75 * np.exp(-((9 * x + 1) ** 2) / 49 - (9 * y + 1) / 10)
            + 0.5 * np.exp(-((9 * x - 7) ** 2 + (9 * y - 3) ** 2) / 4)
            - 0.2 * np.exp(-((9 * x - 4) ** 2) - (9 * y - 7) ** 2))


def overhead(quick):
    rng = np.random.default_rng(0)
    surf = bl.Bezier(rng.random((4, 4, 3)))
    curve = bl.Bezier(rng.random((4, 2)) * 0.8 + 0.1)
    n = 2000 if quick else 20000
    rep = 5 if quick else 9
    flat_s = surf.control_points.reshape(-1, 3).copy()
    flat_c = curve.control_points.reshape(-1, 2).copy()
    core = min(_core.tensor_compose_repeat([3, 3], flat_s, [3], flat_c, n) for _ in range(rep))
    raw, _ = best_of(
        lambda: _core.tensor_compose([3, 3], flat_s, None, [3], flat_c, None, "product"), rep, n
    )
    py, py_median = best_of(lambda: bl.compose(surf, curve), rep, n)
    return {
        "case": "cubic curve into bicubic surface, 3-D points (composed degree 18)",
        "core_us": core * 1e6,
        "native_call_us": raw * 1e6,
        "compose_us": py * 1e6,
        "compose_median_us": py_median * 1e6,
        "overhead_us": (py - core) * 1e6,
        "native_call_overhead_us": (raw - core) * 1e6,
    }


def clough_tocher(quick, scipy_too=True):
    from scipy.interpolate import CloughTocher2DInterpolator as SciCT

    rng = np.random.default_rng(1)
    n, q = (2000, 20000) if quick else (10000, 100000)
    pts = rng.random((n, 2))
    vals = franke(pts[:, 0], pts[:, 1])
    xi = rng.random((q, 2))
    rep = 3 if quick else 5
    out = {"points": n, "queries": q, "threads": _core.num_threads()}
    ours_build, _ = best_of(lambda: bl.CloughTocher2DInterpolator(pts, vals), rep, 1)
    ip = bl.CloughTocher2DInterpolator(pts, vals)
    ours_query, _ = best_of(lambda: ip(xi), rep, 1)
    out.update(ours_build_ms=ours_build * 1e3, ours_query_ms=ours_query * 1e3)
    if scipy_too:
        sci_build, _ = best_of(lambda: SciCT(pts, vals), rep, 1)
        sip = SciCT(pts, vals)
        sci_query, _ = best_of(lambda: sip(xi), rep, 1)
        out.update(scipy_build_ms=sci_build * 1e3, scipy_query_ms=sci_query * 1e3)
        out["max_abs_difference"] = float(np.nanmax(np.abs(ip(xi) - sip(xi))))
    return out


def main():
    quick = "--quick" in sys.argv
    if "--child-ct" in sys.argv:
        print(json.dumps(clough_tocher(quick, scipy_too=False)))
        return
    import scipy

    result = {
        "machine": {
            "python": platform.python_version(),
            "numpy": np.__version__,
            "scipy": scipy.__version__,
            "blossom_cagd": bl.__version__,
            "cpus": os.cpu_count(),
        },
        "compose_overhead": overhead(quick),
        "clough_tocher": clough_tocher(quick),
    }
    env = dict(os.environ, RAYON_NUM_THREADS="1")
    args = [sys.executable, __file__, "--child-ct"] + (["--quick"] if quick else [])
    child = subprocess.run(args, env=env, capture_output=True, text=True, check=True)
    one = json.loads(child.stdout)
    ct = result["clough_tocher"]
    ct["one_thread_build_ms"] = one["ours_build_ms"]
    ct["one_thread_query_ms"] = one["ours_query_ms"]
    ct["build_ratio"] = ct["scipy_build_ms"] / ct["ours_build_ms"]
    ct["query_ratio"] = ct["scipy_query_ms"] / ct["ours_query_ms"]
    ct["one_thread_build_ratio"] = ct["scipy_build_ms"] / one["ours_build_ms"]
    ct["one_thread_query_ratio"] = ct["scipy_query_ms"] / one["ours_query_ms"]
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
