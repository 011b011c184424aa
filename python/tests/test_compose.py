from fractions import Fraction

import numpy as np
import pytest

import blossom_cagd as bl
from reference import tensor_eval, triangle_eval

rng = np.random.default_rng(11)


def composed_reference(outer_pts, inner_pts, t, outer_w=None, inner_w=None):
    k = tensor_eval(inner_pts, t, inner_w)
    return tensor_eval(outer_pts, k, outer_w)


@pytest.mark.parametrize("method", ["product", "direct"])
def test_curve_into_surface_theorem_1(method):
    surf = rng.random((4, 4, 3))        # bicubic
    curve = rng.random((4, 2))          # cubic in the parameter square
    c = bl.compose(bl.Bezier(surf), bl.Bezier(curve), method=method)
    assert c.degree == ((3 + 3) * 3,)
    for t in np.linspace(0, 1, 9):
        np.testing.assert_allclose(c.evaluate(t), composed_reference(surf, curve, [t]), atol=1e-13)


def test_rational_curve_into_rational_surface_theorem_3():
    surf, sw = rng.random((3, 3, 3)), rng.random((3, 3)) + 0.5
    curve, cw = rng.random((3, 2)), rng.random(3) + 0.5
    c = bl.compose(bl.Bezier(surf, sw), bl.Bezier(curve, cw))
    assert c.is_rational
    for t in np.linspace(0, 1, 7):
        want = composed_reference(surf, curve, [t], sw, cw)
        np.testing.assert_allclose(c.evaluate(t), want, atol=1e-13)


def test_surface_into_volume_theorem_2_and_4():
    vol, vw = rng.random((3, 2, 2, 3)), rng.random((3, 2, 2)) + 0.5
    patch = rng.random((2, 3, 3))
    s = bl.compose(bl.Bezier(vol, vw), bl.Bezier(patch))
    # Outer degree (2, 1, 1), inner (1, 2): (2 + 1 + 1)·(1, 2).
    assert s.degree == (4, 8)
    for uv in rng.random((6, 2)):
        want = composed_reference(vol, patch, uv, vw)
        np.testing.assert_allclose(s.evaluate(uv), want, atol=1e-12)


def test_lasser_example_1():
    # A line in a biquadratic surface is a quartic; with the line's ends 3/20 and 17/20 the
    # first coordinate of B_1 is 13/40 (docs/FORMATS.md §6.2 example, by hand: the first
    # coordinate of the surface is u, a linear function, so B_1's is 3/20 + (17/20-3/20)/4).
    outer = bl.Bezier(np.array([
        [[0, 0, 0.0], [0, 0.5, 0.3], [0, 1, 0.1]],
        [[0.5, 0, 0.35], [0.5, 0.5, 0.9], [0.5, 1, 0.45]],
        [[1, 0, 0.1], [1, 0.5, 0.4], [1, 1, 0.2]],
    ]))
    line = bl.Bezier([[Fraction(3, 20), 0.2], [Fraction(17, 20), 0.7]])
    c = bl.compose(outer, line, method="direct")
    assert c.degree == (4,)
    assert abs(c.control_points[1, 0] - 13 / 40) < 1e-15


def test_curve_into_triangle_remark_1():
    n = 3
    ords = rng.random((10, 1))
    dom = np.array([[0, 0], [2, 0], [0, 2.0]])
    tri = bl.Triangle(ords, domain=dom)
    curve = np.array([[0.2, 0.2], [1.0, 0.3], [0.4, 1.1]])
    c = bl.compose(tri, bl.Bezier(curve))
    assert c.degree == (n * 2,)
    m = np.array([[2.0, 0], [0, 2.0]])
    for t in np.linspace(0, 1, 7):
        x = tensor_eval(curve, [t])
        vw = np.linalg.solve(m, x)
        bary = (1 - vw.sum(), vw[0], vw[1])
        np.testing.assert_allclose(c.evaluate(t), triangle_eval(n, ords, bary), atol=1e-13)
    # Barycentric inner points must sum to 1.
    with pytest.raises(bl.BarycentricError, match="summing to 1.5"):
        bl.compose(tri, bl.Bezier([[0.5, 0.5, 0.5], [1, 0, 0]]))


def test_inner_dimension_must_match_outer_parameters():
    with pytest.raises(bl.ShapeError, match="3 coordinates but the outer map has 2 parameters"):
        bl.compose(bl.Bezier(rng.random((2, 2, 3))), bl.Bezier(rng.random((2, 3))))
    with pytest.raises(bl.InputError, match="method"):
        bl.compose(bl.Bezier(rng.random((2, 2, 3))), bl.Bezier(rng.random((2, 2))), "fast")


def test_spline_composition_against_scipy_and_breakpoints():
    from scipy.interpolate import BSpline as SciBSpline

    tu = [0, 0, 0, 0.5, 1, 1, 1]
    tv = [0, 0, 0, 1, 1, 1]
    net = np.array([[0, 0, 0], [0, 0.5, 0.2], [0, 1, 0], [0.3, 0, 0.3], [0.3, 0.5, 0.8],
                    [0.3, 1, 0.2], [0.7, 0, 0.1], [0.7, 0.5, 0.5], [0.7, 1, 0.4], [1, 0, 0],
                    [1, 0.5, 0.3], [1, 1, 0.1]]).reshape(4, 3, 3)
    outer = bl.BSpline((2, 2), (tu, tv), net)
    inner_pts = np.array([[0.1, 0.2], [0.5, 0.9], [0.9, 0.3]])
    r = bl.compose(outer, bl.Bezier(inner_pts))
    assert isinstance(r, bl.SplineComposition)
    assert r.result.degree == (2 * (2 + 2),)
    # The inner curve u(t) = 0.1 + 0.8t crosses the knot line u = 0.5 at t = 1/2.
    assert [b.t for b in r.breakpoints] == [pytest.approx(0.5)]
    b = r.breakpoints[0]
    assert b.crossings[0].direction == 0 and b.crossings[0].knot == 0.5
    assert b.multiplicity == r.result.degree[0] - b.continuity
    assert r.pieces == 2
    for t in np.linspace(0, 1, 11):
        u, v = tensor_eval(inner_pts, [t])
        want = SciBSpline(tv, SciBSpline(tu, net, 2)(u), 2)(v)
        np.testing.assert_allclose(r.result(t), want, atol=1e-12)


def scipy_surface(tu, tv, net, ku, kv):
    from scipy.interpolate import BSpline as SciBSpline

    return lambda u, v: SciBSpline(tv, SciBSpline(tu, net, ku)(u), kv)(v)


def test_spline_curve_into_spline_surface_and_inner_surface():
    from scipy.interpolate import BSpline as SciBSpline

    tu = [0, 0, 0.5, 1, 1]
    tv = [0, 0, 0, 1, 1, 1]
    net = rng.random((3, 3, 3))
    outer = bl.BSpline((1, 2), (tu, tv), net)
    f = scipy_surface(tu, tv, net, 1, 2)
    # An inner B-spline curve with an interior knot at 1/2 (C¹ there).
    ti = [0, 0, 0, 0.5, 1, 1, 1]
    ci = np.array([[0.1, 0.1], [0.2, 0.8], [0.45, 0.3], [0.4, 0.9]])
    inner = bl.BSpline(2, ti, ci)
    r = bl.compose(outer, inner)
    for t in np.linspace(0, 1, 13):
        u, v = SciBSpline(ti, ci, 2)(t)
        np.testing.assert_allclose(r.result(t), f(u, v), atol=1e-12)
    assert any(b.inner_continuity is not None for b in r.breakpoints)
    # An inner Bézier surface inside the outer cell u ≤ 1/2.
    patch = np.array([[[0.05, 0.1], [0.1, 0.9]], [[0.45, 0.2], [0.4, 0.8]]])
    s = bl.compose(outer, bl.Bezier(patch))
    assert s.cells == [(0, 0)] and len(s.knot_lines) == 2
    for uv in rng.random((8, 2)):
        u, v = tensor_eval(patch, uv)
        np.testing.assert_allclose(s.result(uv), f(u, v), atol=1e-12)
    with pytest.raises(bl.BlossomError, match="cell|knot line|crosses"):
        bl.compose(outer, bl.Bezier(np.array([[[0.1, 0.1], [0.1, 0.9]], [[0.9, 0.1], [0.9, 0.9]]])))


def test_rational_triangle_outer_and_rational_inner():
    ords, w = rng.random((6, 2)), rng.random(6) + 0.5
    tri = bl.Triangle(ords, weights=w)
    curve, cw = np.array([[0.1, 0.2], [0.5, 0.1], [0.2, 0.6]]), np.array([1.0, 2.0, 0.7])
    c = bl.compose(tri, bl.Bezier(curve, cw))
    assert c.is_rational and c.degree == (4,)
    for t in np.linspace(0, 1, 7):
        x, y = tensor_eval(curve, [t], cw)
        bary = (1 - x - y, x, y)
        want = triangle_eval(2, ords * w[:, None], bary) / triangle_eval(2, w, bary)
        np.testing.assert_allclose(c.evaluate(t), want, atol=1e-13)
