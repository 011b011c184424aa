import numpy as np
import pytest

import blossom_cagd as bl
from reference import tensor_eval

rng = np.random.default_rng(7)


def test_curve_evaluate_matches_bernstein_sum():
    pts = rng.random((5, 3))
    c = bl.Bezier(pts)
    t = np.linspace(-0.2, 1.2, 15)
    want = np.array([tensor_eval(pts, [x]) for x in t])
    np.testing.assert_allclose(c.evaluate(t), want, rtol=0, atol=1e-13)
    assert c.degree == (4,) and c.dim == 3 and c.para_dim == 1


def test_parameter_shapes():
    c = bl.Bezier(rng.random((3, 2)))
    assert c.evaluate(0.5).shape == (2,)
    assert c.evaluate(np.zeros((4, 5))).shape == (4, 5, 2)
    s = bl.Bezier(rng.random((3, 4, 3)))
    assert s.evaluate([0.1, 0.2]).shape == (3,)
    assert s.evaluate(np.zeros((6, 7, 2))).shape == (6, 7, 3)
    with pytest.raises(bl.ShapeError, match="u: expected shape"):
        s.evaluate(np.zeros((4, 3)))


def test_volume_and_rational_surface():
    vol = rng.random((3, 2, 4, 3))
    v = bl.Bezier(vol)
    u = rng.random((10, 3))
    np.testing.assert_allclose(v(u), [tensor_eval(vol, x) for x in u], atol=1e-13)
    pts = rng.random((3, 3, 4))
    w = rng.random((3, 3)) + 0.5
    s = bl.Bezier(pts, weights=w)
    assert s.is_rational and s.weights.shape == (3, 3)
    u = rng.random((10, 2))
    np.testing.assert_allclose(s(u), [tensor_eval(pts, x, w) for x in u], atol=1e-13)


def test_quarter_circle_is_exact():
    q = bl.Bezier([[1, 0], [1, 1], [0, 1]], weights=[1, np.sqrt(0.5), 1])
    p = q.evaluate(np.linspace(0, 1, 101))
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), 1.0, atol=1e-15)


def test_derivatives_against_finite_differences_and_by_hand():
    pts = rng.random((4, 3, 2))
    s = bl.Bezier(pts)
    u, h = np.array([0.3, 0.6]), 1e-6
    du = (tensor_eval(pts, u + [h, 0]) - tensor_eval(pts, u - [h, 0])) / (2 * h)
    dv = (tensor_eval(pts, u + [0, h]) - tensor_eval(pts, u - [0, h])) / (2 * h)
    np.testing.assert_allclose(s.derivative(u, (1, 0)), du, atol=1e-8)
    np.testing.assert_allclose(s.derivative(u, (0, 1)), dv, atol=1e-8)
    # x(t) = t³ written as a cubic: control points 0, 0, 0, 1; x''' = 6.
    c = bl.Bezier([[0.0], [0.0], [0.0], [1.0]])
    assert c.derivative(0.4, 3).tolist() == [6.0]
    np.testing.assert_allclose(c.derivative(0.5, 1), [0.75], atol=1e-15)


def test_rational_derivative_by_quotient_rule():
    pts = rng.random((3, 2))
    w = np.array([1.0, 2.0, 0.5])
    c = bl.Bezier(pts, weights=w)
    t, h = 0.37, 1e-5
    fd = (tensor_eval(pts, [t + h], w) - tensor_eval(pts, [t - h], w)) / (2 * h)
    np.testing.assert_allclose(c.derivative(t), fd, atol=1e-8)
    fd2 = (tensor_eval(pts, [t + h], w) - 2 * tensor_eval(pts, [t], w)
           + tensor_eval(pts, [t - h], w)) / h**2
    np.testing.assert_allclose(c.derivative(t, 2), fd2, atol=1e-4)


def test_integer_arrays_are_converted_and_objects_refused():
    c = bl.Bezier(np.array([[0, 0], [2, 4]], dtype=np.int32))
    assert c.control_points.dtype == np.float64
    assert c.evaluate(0.5).tolist() == [1.0, 2.0]
    with pytest.raises(bl.InputError, match="object arrays"):
        bl.Bezier(np.array([[0, 0], [1, None]], dtype=object))
    # Exact numbers in lists are read (rounded to the nearest double).
    from fractions import Fraction

    e = bl.Bezier([[Fraction(1, 3), "2/3"], [1, "0.5"]])
    assert e.control_points.tolist() == [[1 / 3, 2 / 3], [1.0, 0.5]]


def test_bad_input_names_argument_and_index():
    pts = rng.random((4, 2))
    pts[3, 1] = np.nan
    with pytest.raises(bl.NonFiniteError, match=r"^control_points\[3\]\[1\]: not finite$"):
        bl.Bezier(pts)
    with pytest.raises(bl.WeightError, match=r"weights\[1\]: -1.0 is not positive"):
        bl.Bezier(rng.random((3, 2)), weights=[1, -1, 1])
    with pytest.raises(bl.ShapeError, match="weights: expected shape"):
        bl.Bezier(rng.random((3, 2)), weights=[1, 1])
    with pytest.raises(bl.ShapeError, match="5 coordinates"):
        bl.Bezier(rng.random((3, 5)))
    with pytest.raises(bl.ShapeError, match="rows of different lengths"):
        bl.Bezier([[0, 0], [1]])
    with pytest.raises(bl.ShapeError):
        bl.Bezier([1.0, 2.0])
    assert issubclass(bl.NonFiniteError, ValueError)


def test_control_points_are_read_only():
    c = bl.Bezier(rng.random((3, 2)))
    with pytest.raises(ValueError):
        c.control_points[0, 0] = 1.0


def test_bspline_against_scipy():
    from scipy.interpolate import BSpline as SciBSpline

    k = 3
    t = np.array([0, 0, 0, 0, 0.3, 0.5, 0.5, 1, 1, 1, 1.0])
    c = rng.random((len(t) - k - 1, 2))
    ours = bl.BSpline(k, t, c)
    ref = SciBSpline(t, c, k)
    x = np.linspace(0, 1, 41)
    np.testing.assert_allclose(ours(x), ref(x), atol=1e-13)
    np.testing.assert_allclose(ours.derivative(x[1:-1]), ref.derivative()(x[1:-1]), atol=1e-11)
    # A surface: scipy along each axis in turn.
    t2 = np.array([0, 0, 0, 0.5, 1, 1, 1.0])
    net = rng.random((len(t) - k - 1, len(t2) - 3, 3))
    s = bl.BSpline((k, 2), (t, t2), net)
    uv = rng.random((12, 2))
    want = []
    for u, v in uv:
        along_u = SciBSpline(t, net, k)(u)          # (m2, 3)
        want.append(SciBSpline(t2, along_u, 2)(v))
    np.testing.assert_allclose(s(uv), want, atol=1e-13)


def test_rational_bspline_circle_and_derivative():
    # A NURBS quarter circle: degree 2, one span.
    s = bl.BSpline(2, [0, 0, 0, 1, 1, 1], [[1, 0], [1, 1], [0, 1]], [1, np.sqrt(0.5), 1])
    p = s(np.linspace(0, 1, 33))
    np.testing.assert_allclose(np.hypot(p[:, 0], p[:, 1]), 1, atol=1e-15)
    d = s.derivative(np.linspace(0.05, 0.95, 7))
    # The tangent is perpendicular to the radius.
    q = s(np.linspace(0.05, 0.95, 7))
    np.testing.assert_allclose(np.sum(d * q, axis=1), 0, atol=1e-13)


def test_bspline_bad_knots():
    with pytest.raises(bl.CountError, match="need"):
        bl.BSpline(2, [0, 0, 0, 1, 1, 1], rng.random((4, 2)))
    with pytest.raises(bl.BlossomError, match="knot"):
        bl.BSpline(1, [0, 1, 0.5, 1], rng.random((2, 2)))
