import pickle

import numpy as np
import pytest

import blossom_cagd as bl

rng = np.random.default_rng(3)


def data(n=200, f=lambda x, y: np.sin(3 * x) * np.cos(2 * y)):
    pts = np.r_[[[0, 0], [1, 0], [0, 1], [1, 1]], rng.random((n, 2))]
    return pts, f(pts[:, 0], pts[:, 1])


def test_close_to_scipy_on_smooth_data():
    from scipy.interpolate import CloughTocher2DInterpolator as Sci

    pts, vals = data(400)
    q = rng.random((500, 2))
    ours, theirs = bl.CloughTocher2DInterpolator(pts, vals)(q), Sci(pts, vals)(q)
    exact = np.sin(3 * q[:, 0]) * np.cos(2 * q[:, 1])
    inner = (q.min(axis=1) > 0.1) & (q.max(axis=1) < 0.9)
    assert np.max(np.abs(ours - exact)[inner]) < 5e-3
    # The same scheme (minimum-energy gradients, the affine-invariant edge rule): SciPy's
    # answer up to its gradient solver's tolerance (1e-6), even near the hull.
    assert np.max(np.abs(ours - theirs)) < 1e-5


def test_call_shapes_and_fill_value():
    pts, vals = data(50)
    ip = bl.CloughTocher2DInterpolator(pts, vals, fill_value=-7.0)
    q = rng.random((3, 4, 2))
    assert ip(q).shape == (3, 4)
    np.testing.assert_array_equal(ip(q[..., 0], q[..., 1]), ip(q))
    assert ip(0.5, 0.5).shape == ()
    assert ip([2.0, 2.0]).tolist() == [-7.0]
    multi = np.column_stack([vals, 2 * vals, -vals])
    ip3 = bl.CloughTocher2DInterpolator(pts, multi.reshape(-1, 3, 1))
    out = ip3(q)
    assert out.shape == (3, 4, 3, 1)
    np.testing.assert_allclose(out[..., 1, 0], 2 * ip(q), atol=1e-14)
    assert ip3.gradient(q).shape == (3, 4, 3, 1, 2)


def test_gradients_of_a_quadratic_and_given_gradients():
    f = lambda x, y: 1 + x * x - x * y + 2 * y * y  # noqa: E731
    grad = lambda x, y: np.stack([2 * x - y, -x + 4 * y], axis=-1)  # noqa: E731
    pts, vals = data(60, f)
    q = rng.random((40, 2)) * 0.8 + 0.1
    # With exact vertex gradients the C¹ scheme (centroid-linear edges) reproduces quadratics.
    ip = bl.CloughTocher2DInterpolator(pts, vals, gradients=grad(pts[:, 0], pts[:, 1]))
    np.testing.assert_allclose(ip(q), f(q[:, 0], q[:, 1]), atol=1e-12)
    np.testing.assert_allclose(ip.gradient(q), grad(q[:, 0], q[:, 1]), atol=1e-11)
    # Rescaling changes the coordinates, not the interpolant's gradient in them.
    ipr = bl.CloughTocher2DInterpolator(pts * [10, 1], vals, rescale=True,
                                         gradients=grad(pts[:, 0], pts[:, 1]) / [10, 1])
    np.testing.assert_allclose(ipr.gradient(q * [10, 1]), grad(q[:, 0], q[:, 1]) / [10, 1],
                               atol=1e-10)


def test_c2_scheme_reproduces_a_cubic():
    f = lambda x, y: x**3 - 2 * x * y * y + y - 0.5 * x * x  # noqa: E731
    pts, vals = data(150, f)
    ip = bl.CloughTocher2DInterpolator(pts, vals, scheme="c2")
    q = rng.random((60, 2)) * 0.6 + 0.2
    np.testing.assert_allclose(ip(q), f(q[:, 0], q[:, 1]), atol=1e-8)
    strict = bl.CloughTocher2DInterpolator(pts, vals, scheme="c2", c2_joins="strict")
    assert strict.c1_edges == []


def test_given_triangles_and_complex_values():
    pts = np.array([[0, 0], [1, 0], [0, 1], [1, 1.0]])
    vals = np.array([0, 1, 2, 3.0]) * (1 - 2j)
    ip = bl.CloughTocher2DInterpolator(pts, vals, triangles=[[0, 1, 3], [0, 3, 2]])
    assert sorted(map(sorted, ip.triangles.tolist())) == [[0, 1, 3], [0, 2, 3]]
    out = ip(pts)
    assert out.dtype == complex
    np.testing.assert_allclose(out, vals, atol=1e-14)


def test_pickle_roundtrip_keeps_modified_gradients():
    pts, vals = data(30)
    ip = bl.CloughTocher2DInterpolator(pts, vals)
    ip.grad[...] = 0
    a = ip(0.4, 0.6)
    ip2 = pickle.loads(pickle.dumps(ip))
    assert ip2(0.4, 0.6) == a


def test_bad_input():
    pts, vals = data(20)
    with pytest.raises(bl.ShapeError, match="values"):
        bl.CloughTocher2DInterpolator(pts, vals[:-1])
    with pytest.raises(bl.InputError, match="scheme"):
        bl.CloughTocher2DInterpolator(pts, vals, scheme="c3")
    with pytest.raises(bl.InputError, match="edge rule"):
        bl.CloughTocher2DInterpolator(pts, vals, edge="sideways")
    bad = pts.copy()
    bad[4, 1] = np.inf
    with pytest.raises(bl.NonFiniteError, match=r"points\[4\]\[1\]"):
        bl.CloughTocher2DInterpolator(bad, vals)
    with pytest.raises(bl.ShapeError, match=r"triangles\[0\]\[2\]"):
        bl.CloughTocher2DInterpolator(pts, vals, triangles=[[0, 1, 99]])
    with pytest.raises(bl.ShapeError, match="gradients: expected shape"):
        bl.CloughTocher2DInterpolator(pts, vals, gradients=np.zeros((len(pts), 3)))
    with pytest.raises(bl.DegenerateError):
        bl.CloughTocher2DInterpolator([[0, 0], [1, 1], [2, 2]], [1, 2, 3])
