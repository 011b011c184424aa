"""The heavy calls release the interpreter: four threads at once get the same results."""

import threading

import numpy as np

import blossom_cagd as bl


def test_four_threads_at_once():
    rng = np.random.default_rng(1)
    surf = bl.Bezier(rng.random((4, 4, 3)))
    curve = bl.Bezier(rng.random((4, 2)))
    pts = rng.random((2000, 2))
    vals = np.sin(pts[:, 0]) + pts[:, 1] ** 2
    q = rng.random((20000, 2))
    tri_pts = [[0, 0], [1, 0], [0, 1], ["1/3", "1/3"]]
    tris = [[0, 1, 3], [1, 2, 3], [2, 0, 3]]

    def work():
        return (
            bl.compose(surf, curve).control_points.copy(),
            bl.CloughTocher2DInterpolator(pts, vals)(q),
            bl.dimension(tri_pts, tris, 3, 1).dimension,
            bl.Scene.of(surfaces=[surf], curves=[curve]).render(size=(120, 80)),
        )

    want = work()
    results, errors = [None] * 4, []

    def run(i):
        try:
            for _ in range(3):
                results[i] = work()
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=run, args=(i,)) for i in range(4)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors
    for r in results:
        np.testing.assert_array_equal(r[0], want[0])
        np.testing.assert_array_equal(r[1], want[1])
        assert r[2] == want[2] == 12
        assert r[3] == want[3]


def test_a_python_thread_runs_during_a_native_call():
    # With a long switch interval a thread that holds the interpreter keeps it: the counting
    # thread can only count while the main thread is inside a native call that released it.
    import sys

    rng = np.random.default_rng(2)
    pts = rng.random((5000, 2))
    ip = bl.CloughTocher2DInterpolator(pts, pts[:, 0] * pts[:, 1])
    q = rng.random((400000, 2))
    done = threading.Event()
    count = [0]

    def counter():
        while not done.is_set():
            count[0] += 1

    old = sys.getswitchinterval()
    sys.setswitchinterval(0.5)
    try:
        t = threading.Thread(target=counter)
        t.start()
        before = count[0]
        ip._core.evaluate(q, np.nan, True)
        during = count[0] - before
        done.set()
        t.join()
    finally:
        sys.setswitchinterval(old)
    assert during > 0
