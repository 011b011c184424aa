import numpy as np
import pytest

import blossom_cagd as bl
from reference import triangle_eval

rng = np.random.default_rng(5)


def random_bary(q):
    b = rng.random((q, 3))
    return b / b.sum(axis=1, keepdims=True)


def test_evaluate_matches_bernstein_sum():
    n = 4
    ords = rng.random((15, 3))
    t = bl.Triangle(ords)
    assert t.degree == n and t.dim == 3
    b = random_bary(20)
    np.testing.assert_allclose(t(b), [triangle_eval(n, ords, x) for x in b], atol=1e-13)
    f = bl.Triangle(ords[:, 0])
    assert f(b).shape == (20,)


def test_rational_triangle_value():
    ords, w = rng.random((6, 2)), rng.random(6) + 0.5
    t = bl.Triangle(ords, weights=w)
    for x in random_bary(5):
        num = triangle_eval(2, ords * w[:, None], x)
        den = triangle_eval(2, w, x)
        np.testing.assert_allclose(t(x), num / den, atol=1e-14)


def test_elevation_keeps_the_polynomial():
    t = bl.Triangle(rng.random(10))
    e = t.elevate(2)
    assert e.degree == 5 and e.control_points.shape == (21,)
    b = random_bary(30)
    np.testing.assert_allclose(e(b), t(b), atol=1e-14)


def test_subdivision_pieces_agree_with_the_parent():
    dom = np.array([[0.0, 0.0], [3.0, 0.5], [1.0, 2.0]])
    t = bl.Triangle(rng.random((10, 1)), domain=dom)
    u = np.array([0.2, 0.5, 0.3])
    pieces = t.subdivide(u)
    for p in pieces:
        for bary in random_bary(5):
            xy = bary @ p.domain
            np.testing.assert_allclose(p.evaluate(bary), t.evaluate_at(xy), atol=1e-13)
    np.testing.assert_allclose(pieces[0].domain[0], u @ dom)


def test_blossom_diagonal_and_symmetry():
    t = bl.Triangle(rng.random((10, 2)))
    x = random_bary(1)[0]
    np.testing.assert_allclose(t.blossom([x, x, x]), t(x), atol=1e-14)
    a, b, c = random_bary(3)
    np.testing.assert_allclose(t.blossom([a, b, c]), t.blossom([c, a, b]), atol=1e-14)
    with pytest.raises(bl.ShapeError, match=r"args: expected shape \(3, 3\)"):
        t.blossom([a, b])


def test_degree_from_ordinate_count():
    with pytest.raises(bl.CountError, match="7 ordinates"):
        bl.Triangle(np.zeros(7))
    with pytest.raises(bl.DegenerateError, match="collinear"):
        bl.Triangle(np.zeros(3), domain=[[0, 0], [1, 1], [2, 2]])


def test_join_reproduces_a_global_quadratic():
    # f(x, y) = 1 + x - 2y + x² + 3xy - y² on T1 = (0,0), (1,0), (0,1); its C² neighbour over
    # (P1, P2, P4) is f again (n = r = 2), its C¹ neighbour agrees with f to first order across
    # the edge.
    f = lambda x, y: 1 + x - 2 * y + x * x + 3 * x * y - y * y  # noqa: E731
    dom = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    # Ordinates of f by blossoming f by hand: write f in barycentric form via interpolation
    # at the six domain points of degree 2 (a linear solve, independent of the code).
    nodes = [(dom[0] * i + dom[1] * j + dom[2] * k) / 2 for k in range(3) for j in range(3 - k)
             for i in [2 - j - k]]
    basis = lambda b: [triangle_eval(2, np.eye(6)[m], b) for m in range(6)]  # noqa: E731
    bary_nodes = [(1 - x - y, x, y) for x, y in nodes]
    A = np.array([basis(b) for b in bary_nodes])
    ords = np.linalg.solve(A, [f(*p) for p in nodes])
    patch = bl.Triangle(ords, domain=dom)
    p4 = np.array([0.6, -0.8])
    j = bl.join(patch, p4, 2)
    assert j.free == 0 and j.determined.all()
    np.testing.assert_allclose(j.u0, [1 - 0.6 + 0.8, 0.6, -0.8], atol=1e-15)
    tri2 = np.array([dom[0], dom[1], p4])
    for b in random_bary(8):
        x, y = b @ tri2
        np.testing.assert_allclose(j.result(b), f(x, y), atol=1e-13)
    j1 = bl.join(patch, p4, 1)
    assert j1.free == 1 and j1.determined.sum() == 5
    with pytest.raises(bl.InputError, match="domain"):
        bl.join(bl.Triangle(ords), p4, 1)


def test_dimension_farin_and_morgan_scott():
    from fractions import Fraction as F

    d = bl.dimension([[0, 0], [1, 0], [0, 1], ["1/3", "1/3"]],
                     [[0, 1, 3], [1, 2, 3], [2, 0, 3]], 3, 1)
    assert d.dimension == 12 and d.proven and d.determining_set.shape == (12, 2)
    # Continuous piecewise linears: one per vertex.
    pts = rng.random((9, 2)).tolist()
    from scipy.spatial import Delaunay

    tri = Delaunay(np.array(pts)).simplices
    assert bl.dimension(pts, tri, 1, 0).dimension == 9
    # S_2^0: V + E (one ordinate per vertex and per edge).
    edges = {tuple(sorted((t[a], t[b]))) for t in tri for a, b in ((0, 1), (1, 2), (2, 0))}
    assert bl.dimension(pts, tri, 2, 0).dimension == 9 + len(edges)
    ms_pts = [["0", "0"], ["1", "0"], ["0", "1"], [F(5, 12), F(5, 12)], ["1/6", "5/12"],
              ["5/12", "1/6"]]
    ms_tri = [[0, 1, 5], [1, 2, 3], [2, 0, 4], [0, 5, 4], [1, 3, 5], [2, 4, 3], [3, 4, 5]]
    sym = bl.dimension(ms_pts, ms_tri, 2, 1)
    assert sym.dimension == 7 and sym.proven
    assert sym.lower_bound == 6 and sym.farin == 6 and sym.notes
    moved = [p[:] for p in ms_pts]
    moved[3] = ["2/5", "5/12"]
    assert bl.dimension(moved, ms_tri, 2, 1).dimension == 6
    for f in sym.fields:
        assert hasattr(sym, f), f
    assert sym == bl.dimension(ms_pts, ms_tri, 2, 1) and sym != bl.dimension(moved, ms_tri, 2, 1)


def test_dimension_bad_input():
    with pytest.raises(bl.NonFiniteError, match=r"points\[1\]\[0\]: not finite"):
        bl.dimension([[0, 0], [float("nan"), 0], [0, 1]], [[0, 1, 2]], 1, 0)
    with pytest.raises(bl.InputError, match=r"points\[1\]\[1\]"):
        bl.dimension([[0, 0], [1, "x"], [0, 1]], [[0, 1, 2]], 1, 0)
    with pytest.raises(bl.ShapeError, match="triangles"):
        bl.dimension([[0, 0], [1, 0], [0, 1]], [[0, 1, 2, 3]], 1, 0)
    with pytest.raises(bl.BlossomError, match="smoothness|r"):
        bl.dimension([[0, 0], [1, 0], [0, 1]], [[0, 1, 2]], 1, 3)
