"""Bézier maps, B-splines, Bézier triangles, composition, joins and dimensions."""

import json
from fractions import Fraction  # noqa: F401 (the doctests use it)

import numpy as np

from . import _core
from ._convert import float_array, json_rows, weights_array
from ._errors import CountError, InputError, ShapeError

__all__ = [
    "Bezier",
    "BSpline",
    "Triangle",
    "compose",
    "join",
    "dimension",
    "SplineComposition",
    "Breakpoint",
    "Crossing",
    "KnotLine",
    "JoinResult",
    "DimensionResult",
]


def _dim_ok(dim, name):
    if not 1 <= dim <= 4:
        raise ShapeError(f"{name}: points with {dim} coordinates are not supported (1 to 4)")


def _params(u, k):
    """Parameter rows (q, k) and the leading shape of the output."""
    a = float_array(u, "u")
    if k == 1:
        return a.reshape(-1, 1), a.shape
    if a.ndim == 0 or a.shape[-1] != k:
        raise ShapeError(f"u: expected shape (..., {k}) for a map of {k} parameters, got {a.shape}")
    return a.reshape(-1, k), a.shape[:-1]


def _orders(orders, k):
    if isinstance(orders, (int, np.integer)):
        orders = (int(orders),) if k == 1 else None
        if orders is None:
            raise ShapeError(f"orders: a map of {k} parameters needs {k} orders")
    orders = tuple(int(o) for o in orders)
    if len(orders) != k:
        raise ShapeError(f"orders: expected {k} entries, got {len(orders)}")
    for i, o in enumerate(orders):
        if o < 0:
            raise InputError(f"orders[{i}]: {o} is negative")
    return list(orders)


def _readonly(a):
    v = a.view()
    v.flags.writeable = False
    return v


class Bezier:
    """A tensor-product Bézier map with any number of parameters, polynomial or rational.

    ``control_points`` has shape (l+1, m+1, ..., dim): one axis per parameter (the degree in
    that parameter plus one) and the coordinates last (1 to 4 of them); the index order is
    that of docs/FORMATS.md §3.1 (row-major, the last parameter fastest). ``weights``
    (optional, positive, shape (l+1, m+1, ...)) make it rational; the control points are then
    Euclidean (the NURBS convention). The parameter domain is the unit cube.

    >>> import numpy as np
    >>> line = Bezier([[0.0, 0.0], [2.0, 1.0]])
    >>> line.degree, line.dim
    ((1,), 2)
    >>> line.evaluate([0.0, 0.5, 1.0]).tolist()
    [[0.0, 0.0], [1.0, 0.5], [2.0, 1.0]]
    >>> quarter = Bezier([[1, 0], [1, 1], [0, 1]], weights=[1, 2 ** -0.5, 1])
    >>> p = quarter.evaluate(0.3)
    >>> bool(abs(np.hypot(*p) - 1) < 1e-15)
    True
    """

    __slots__ = ("_points", "_flat", "_weights", "_flat_w", "_degree")

    def __init__(self, control_points, weights=None):
        p = float_array(control_points, "control_points", min_ndim=2)
        if 0 in p.shape:
            raise ShapeError(f"control_points: empty axis in shape {p.shape}")
        _dim_ok(p.shape[-1], "control_points")
        w = weights_array(weights, "weights", p.shape[:-1])
        self._set([int(s) - 1 for s in p.shape[:-1]], p.reshape(-1, p.shape[-1]), w)

    def _set(self, degree, flat, weights):
        self._degree = tuple(degree)
        self._flat = flat
        self._points = None
        self._flat_w = None if weights is None else np.ascontiguousarray(weights.reshape(-1))
        self._weights = None

    def _shape(self):
        return tuple([d + 1 for d in self._degree])

    @classmethod
    def _from_parts(cls, degree, flat, weights):
        obj = cls.__new__(cls)
        obj._set(degree, flat, weights)
        return obj

    @property
    def degree(self):
        """The degree in each parameter, a tuple."""
        return self._degree

    @property
    def para_dim(self):
        """The number of parameters."""
        return len(self._degree)

    @property
    def dim(self):
        """The number of coordinates of a control point."""
        return self._flat.shape[1]

    @property
    def control_points(self):
        """The control points, shape (l+1, m+1, ..., dim) (read-only view)."""
        if self._points is None:
            self._points = self._flat.reshape(self._shape() + (self._flat.shape[1],))
        return _readonly(self._points)

    @property
    def weights(self):
        """The weights, shape (l+1, m+1, ...), or None for a polynomial map."""
        if self._flat_w is None:
            return None
        if self._weights is None:
            self._weights = self._flat_w.reshape(self._shape())
        return _readonly(self._weights)

    @property
    def is_rational(self):
        """Whether the map has weights."""
        return self._flat_w is not None

    def evaluate(self, u):
        """The points at the parameters ``u``.

        For a curve ``u`` may have any shape (one parameter per entry) and the result has
        shape ``u.shape + (dim,)``; for K parameters ``u`` has shape (..., K) and the result
        (..., dim).

        >>> s = Bezier([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])
        >>> s.evaluate([[0.5, 0.5], [1, 1]]).tolist()
        [[0.5, 0.5, 0.25], [1.0, 1.0, 1.0]]
        """
        rows, shape = _params(u, self.para_dim)
        out = _core.tensor_eval(list(self._degree), self._flat, self._flat_w, rows)
        return out.reshape(shape + (self.dim,))

    __call__ = evaluate

    def derivative(self, u, orders=1):
        """The partial derivative of the given ``orders`` (one per parameter) at ``u``.

        >>> c = Bezier([[0.0], [1.0], [3.0]])   # x(t) = 2t(1-t) + 3t² = 2t + t²
        >>> c.derivative([0.0, 1.0]).tolist()
        [[2.0], [4.0]]
        >>> c.derivative(0.5, 2).tolist()
        [2.0]
        """
        rows, shape = _params(u, self.para_dim)
        o = _orders(orders, self.para_dim)
        out = _core.tensor_eval(list(self._degree), self._flat, self._flat_w, rows, o)
        return out.reshape(shape + (self.dim,))

    def _json(self):
        obj = {
            "type": "tensor",
            "degree": list(self._degree),
            "points": self._flat.tolist(),
        }
        if self._flat_w is not None:
            obj["weights"] = self._flat_w.tolist()
        return obj

    def __repr__(self):
        kind = "rational " if self.is_rational else ""
        return f"<{kind}Bezier degree={self._degree} dim={self.dim}>"


class BSpline:
    """A tensor-product B-spline with any number of parameters, polynomial or rational (NURBS).

    ``degree`` is an int (a curve) or one int per parameter; ``knots`` one full,
    non-decreasing knot vector per parameter (m_d + p_d + 1 knots for m_d control points);
    ``control_points`` has shape (m_1, ..., m_K, dim) in the order of docs/FORMATS.md §3.4;
    ``weights`` (optional) shape (m_1, ..., m_K). The domain is [t_p, t_m] per parameter.

    >>> c = BSpline(1, [0, 0, 1, 2, 2], [[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
    >>> c.evaluate([0.5, 1.5]).tolist()
    [[0.5, 1.0], [1.5, 1.0]]
    >>> c.domain
    ((0.0, 2.0),)
    """

    __slots__ = ("_degree", "_knots", "_points", "_flat", "_weights", "_flat_w")

    def __init__(self, degree, knots, control_points, weights=None):
        if isinstance(degree, (int, np.integer)):
            degree = (int(degree),)
            knots = [knots]
        degree = tuple(int(d) for d in degree)
        if len(knots) != len(degree):
            raise CountError(f"knots: expected {len(degree)} knot vectors, got {len(knots)}")
        kn = tuple(float_array(k, f"knots[{i}]", ndim=1) for i, k in enumerate(knots))
        p = float_array(control_points, "control_points", ndim=len(degree) + 1)
        _dim_ok(p.shape[-1], "control_points")
        for d, (deg, k) in enumerate(zip(degree, kn)):
            m = len(k) - deg - 1
            if m != p.shape[d]:
                raise CountError(
                    f"control_points: axis {d} has {p.shape[d]} points, but {len(k)} knots of "
                    f"degree {deg} need {m}"
                )
        w = weights_array(weights, "weights", p.shape[:-1])
        self._degree, self._knots, self._points = degree, kn, p
        self._flat = p.reshape(-1, p.shape[-1])
        self._weights = w
        self._flat_w = None if w is None else np.ascontiguousarray(w.reshape(-1))
        # The core checks the knot vectors (order, multiplicities, a non-empty domain).
        _core.bspline_eval(
            list(degree), [k.tolist() for k in kn], self._flat, self._flat_w,
            np.array([[k[deg] for k, deg in zip(kn, degree)]]),
        )

    @property
    def degree(self):
        """The degree in each parameter, a tuple."""
        return self._degree

    @property
    def knots(self):
        """The knot vectors, a tuple of arrays."""
        return tuple(_readonly(k) for k in self._knots)

    @property
    def para_dim(self):
        """The number of parameters."""
        return len(self._degree)

    @property
    def dim(self):
        """The number of coordinates of a control point."""
        return self._flat.shape[1]

    @property
    def control_points(self):
        """The control points, shape (m_1, ..., m_K, dim) (read-only view)."""
        return _readonly(self._points)

    @property
    def weights(self):
        """The weights, or None for a polynomial spline."""
        return None if self._weights is None else _readonly(self._weights)

    @property
    def is_rational(self):
        """Whether the spline has weights."""
        return self._weights is not None

    @property
    def domain(self):
        """((t_p, t_m), ...) per parameter."""
        return tuple(
            (float(k[p]), float(k[len(k) - p - 1])) for k, p in zip(self._knots, self._degree)
        )

    def _eval(self, u, orders):
        rows, shape = _params(u, self.para_dim)
        out = _core.bspline_eval(
            list(self._degree), [k.tolist() for k in self._knots], self._flat,
            self._flat_w, rows, orders,
        )
        return out.reshape(shape + (self.dim,))

    def evaluate(self, u):
        """The points at the parameters ``u`` (shapes as for :meth:`Bezier.evaluate`).

        >>> s = BSpline((1, 1), ([0, 0, 1, 1], [0, 0, 1, 1]),
        ...             [[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])
        >>> s.evaluate([0.5, 0.5]).tolist()
        [0.5, 0.5, 0.25]
        """
        return self._eval(u, None)

    __call__ = evaluate

    def derivative(self, u, orders=1):
        """The partial derivative of the given ``orders`` (one per parameter) at ``u``.

        >>> c = BSpline(2, [0, 0, 0, 1, 1, 1], [[0.0], [1.0], [3.0]])
        >>> c.derivative([0.0, 1.0]).tolist()
        [[2.0], [4.0]]
        """
        return self._eval(u, _orders(orders, self.para_dim))

    def _json(self):
        obj = {
            "type": "bspline",
            "degree": list(self._degree),
            "knots": [k.tolist() for k in self._knots],
            "points": self._flat.tolist(),
        }
        if self._flat_w is not None:
            obj["weights"] = self._flat_w.tolist()
        return obj

    @classmethod
    def _from_json(cls, obj):
        degree = tuple(obj["degree"])
        knots = [np.asarray(k, dtype=float) for k in obj["knots"]]
        pts = np.asarray(obj["points"], dtype=float)
        shape = tuple(len(k) - p - 1 for k, p in zip(knots, degree))
        pts = pts.reshape(shape + (pts.shape[-1],))
        w = obj.get("weights")
        w = None if w is None else np.asarray(w, dtype=float).reshape(shape)
        return cls(degree, knots, pts, w)

    def __repr__(self):
        kind = "rational " if self.is_rational else ""
        return f"<{kind}BSpline degree={self._degree} dim={self.dim}>"


def _triangle_degree(n_ord):
    n = int(round((np.sqrt(8 * n_ord + 1) - 3) / 2))
    if n < 0 or (n + 1) * (n + 2) // 2 != n_ord:
        raise CountError(
            f"control_points: {n_ord} ordinates is not (n+1)(n+2)/2 for any degree n"
        )
    return n


class Triangle:
    """A Bézier triangle of degree n, polynomial or rational (Farin 1980).

    ``control_points`` holds the (n+1)(n+2)/2 ordinates b_ijk in the order of
    docs/FORMATS.md §3.2 (``for k in 0..n: for j in 0..n-k: i = n-j-k``): shape (N,) for a
    functional patch (a height) or (N, dim) for points with 1 to 4 coordinates. ``domain``
    (optional, shape (3, 2)) is the triangle (P1, P2, P3) in the plane; without it the unit
    triangle (0, 0), (1, 0), (0, 1).

    >>> t = Triangle([0.0, 0.0, 1.0])          # degree 1, the function w
    >>> t.degree
    1
    >>> t.evaluate([[1, 0, 0], [0.2, 0.3, 0.5]]).tolist()
    [0.0, 0.5]
    """

    __slots__ = ("_degree", "_flat", "_weights", "_domain", "_scalar")

    def __init__(self, control_points, weights=None, domain=None):
        p = float_array(control_points, "control_points")
        scalar = p.ndim == 1
        if scalar:
            p = p.reshape(-1, 1)
        if p.ndim != 2:
            raise ShapeError(f"control_points: expected shape (N,) or (N, dim), got {p.shape}")
        _dim_ok(p.shape[1], "control_points")
        n = _triangle_degree(p.shape[0])
        w = weights_array(weights, "weights", (p.shape[0],))
        d = None
        if domain is not None:
            d = float_array(domain, "domain")
            if d.shape != (3, 2):
                raise ShapeError(f"domain: expected shape (3, 2), got {d.shape}")
            area = (d[1, 0] - d[0, 0]) * (d[2, 1] - d[0, 1]) - (d[2, 0] - d[0, 0]) * (
                d[1, 1] - d[0, 1]
            )
            if area == 0:
                from ._errors import DegenerateError

                raise DegenerateError("domain: the three vertices are collinear")
        self._set(n, p, w, d, scalar)

    def _set(self, n, flat, w, domain, scalar):
        self._degree, self._flat, self._weights = n, np.ascontiguousarray(flat), w
        self._domain, self._scalar = domain, scalar

    @classmethod
    def _from_parts(cls, n, flat, w, domain, scalar):
        obj = cls.__new__(cls)
        obj._set(n, flat, w, domain, scalar)
        return obj

    @property
    def degree(self):
        """The degree n."""
        return self._degree

    @property
    def dim(self):
        """The number of coordinates of an ordinate (1 for a functional patch)."""
        return self._flat.shape[1]

    @property
    def control_points(self):
        """The ordinates, shape (N,) for a functional patch or (N, dim) (read-only view)."""
        return _readonly(self._flat[:, 0] if self._scalar else self._flat)

    @property
    def weights(self):
        """The weights, shape (N,), or None."""
        return None if self._weights is None else _readonly(self._weights)

    @property
    def domain(self):
        """The domain triangle (3, 2), or None for the unit triangle."""
        return None if self._domain is None else _readonly(self._domain)

    def _domain_or_unit(self):
        if self._domain is None:
            return np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
        return self._domain

    def _out(self, out, shape):
        if self._scalar:
            return out[:, 0].reshape(shape)
        return out.reshape(shape + (self.dim,))

    def evaluate(self, bary):
        """The patch at barycentric coordinates (..., 3) with respect to (P1, P2, P3)."""
        b = float_array(bary, "bary")
        if b.ndim == 0 or b.shape[-1] != 3:
            raise ShapeError(f"bary: expected shape (..., 3), got {b.shape}")
        out = _core.triangle_eval(self._degree, self._flat, self._weights, b.reshape(-1, 3))
        return self._out(out, b.shape[:-1])

    __call__ = evaluate

    def barycentric(self, xy):
        """Barycentric coordinates (..., 3) of cartesian points (..., 2) in the domain.

        >>> Triangle([0.0, 0.0, 1.0], domain=[[0, 0], [2, 0], [0, 2]]).barycentric([1, 1]).tolist()
        [0.0, 0.5, 0.5]
        """
        p = float_array(xy, "xy")
        if p.ndim == 0 or p.shape[-1] != 2:
            raise ShapeError(f"xy: expected shape (..., 2), got {p.shape}")
        d = self._domain_or_unit()
        m = np.array([[d[1, 0] - d[0, 0], d[2, 0] - d[0, 0]], [d[1, 1] - d[0, 1], d[2, 1] - d[0, 1]]])
        vw = np.linalg.solve(m, (p - d[0]).reshape(-1, 2).T).T
        out = np.column_stack([1.0 - vw[:, 0] - vw[:, 1], vw[:, 0], vw[:, 1]])
        return out.reshape(p.shape[:-1] + (3,))

    def evaluate_at(self, xy):
        """The patch at cartesian points (..., 2) of its domain.

        >>> Triangle([0.0, 0.0, 1.0], domain=[[0, 0], [2, 0], [0, 2]]).evaluate_at([1, 1]).tolist()
        0.5
        """
        return self.evaluate(self.barycentric(xy))

    def elevate(self, r=1):
        """The same patch written with degree n + r (Farin's eq. (25)).

        >>> e = Triangle([0.0, 0.0, 1.0]).elevate()
        >>> e.degree, e.control_points.tolist()
        (2, [0.0, 0.0, 0.0, 0.5, 0.5, 1.0])
        """
        if int(r) < 0:
            raise InputError(f"r: {r} is negative")
        p, w = _core.triangle_elevate(self._degree, self._flat, self._weights, int(r))
        return Triangle._from_parts(
            self._degree + int(r), p, w if self._weights is not None else None,
            self._domain, self._scalar,
        )

    def subdivide(self, u):
        """The three patches of the split at the barycentric point ``u``: over (U, P2, P3),
        (P1, U, P3) and (P1, P2, U), U the point u.

        >>> a, b, c = Triangle([0.0, 0.0, 1.0]).subdivide([1/3, 1/3, 1/3])
        >>> [round(x, 12) for x in c.control_points.tolist()]
        [0.0, 0.0, 0.333333333333]
        """
        uu = float_array(u, "u")
        if uu.shape != (3,):
            raise ShapeError(f"u: expected 3 barycentric coordinates, got shape {uu.shape}")
        pieces = _core.triangle_subdivide(
            self._degree, self._flat, self._weights, [float(x) for x in uu]
        )
        d = self._domain_or_unit()
        uxy = uu @ d
        out = []
        for which, (p, w) in enumerate(pieces):
            dom = d.copy()
            dom[which] = uxy
            out.append(
                Triangle._from_parts(
                    self._degree, p, w if self._weights is not None else None,
                    dom, self._scalar,
                )
            )
        return tuple(out)

    def blossom(self, args):
        """The blossom (polar form) b(u_1, ..., u_n) at n barycentric arguments (n, 3).

        >>> t = Triangle([0.0, 1.0, 0.0, 0.0, 0.0, 0.0])   # degree 2, b_110 = 1: 2uv
        >>> t.blossom([[1, 0, 0], [0, 1, 0]]).tolist()   # b(P1, P2) = b_110
        1.0
        >>> t.blossom([[0.5, 0.5, 0], [0.5, 0.5, 0]]).tolist()   # the diagonal: 2·(1/2)(1/2)
        0.5
        """
        a = float_array(args, "args", ndim=2)
        if a.shape != (self._degree, 3):
            raise ShapeError(f"args: expected shape ({self._degree}, 3), got {a.shape}")
        p = np.array(_core.triangle_blossom(self._degree, self._flat, self._weights, a))
        return p[0] if self._scalar else p

    def _json(self, with_domain=True):
        obj = {
            "type": "triangle",
            "degree": self._degree,
            "points": self._flat.tolist(),
        }
        if with_domain and self._domain is not None:
            obj["domain"] = self._domain.tolist()
        if self._weights is not None:
            obj["weights"] = self._weights.tolist()
        return obj

    def __repr__(self):
        kind = "rational " if self._weights is not None else ""
        return f"<{kind}Triangle degree={self._degree} dim={self.dim}>"


class _Record:
    """A result with named fields (``fields`` lists them; ``as_dict()`` gives them all)."""

    fields: tuple = ()

    def __init__(self, **kw):
        self.__dict__.update(kw)

    def as_dict(self):
        """The fields as a dict."""
        return {k: getattr(self, k) for k in self.fields if hasattr(self, k)}

    def __repr__(self):
        inner = ", ".join(f"{k}={getattr(self, k)!r}" for k in self.fields if hasattr(self, k))
        return f"{type(self).__name__}({inner})"

    def __eq__(self, other):
        if type(self) is not type(other):
            return NotImplemented
        a, b = self.as_dict(), other.as_dict()
        if a.keys() != b.keys():
            return False
        for k in a:
            x, y = a[k], b[k]
            if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
                if not np.array_equal(x, y):
                    return False
            elif x != y:
                return False
        return True

    __hash__ = None  # type: ignore[assignment]


class Crossing(_Record):
    """An outer knot line u_d = ξ crossed at a breakpoint: ``direction``, ``knot``,
    ``root_multiplicity`` (of u_d(t) − ξ) and ``outer_continuity`` (across that line)."""

    fields = ("direction", "knot", "root_multiplicity", "outer_continuity")


class Breakpoint(_Record):
    """A breakpoint of a composed spline curve (Lasser §V): parameter ``t``, the
    ``continuity`` attained, the ``guaranteed`` one, the knot's ``multiplicity``,
    ``inner_continuity`` (None where t is not an inner knot), ``crossings`` and ``param``
    (the inner point K(t))."""

    fields = (
        "t", "continuity", "guaranteed", "multiplicity", "inner_continuity", "crossings",
        "param",
    )


class KnotLine(_Record):
    """A knot line of a composed spline surface in one inner direction: ``t``,
    ``continuity``, ``guaranteed``, ``multiplicity``."""

    fields = ("t", "continuity", "guaranteed", "multiplicity")


class SplineComposition(_Record):
    """The spline composition of Lasser §V.

    ``result`` is the minimal B-spline of the composition; for an inner curve
    ``breakpoints`` (a list of :class:`Breakpoint`), ``pieces`` (polynomial pieces) and
    ``parts`` (with ``clip``, when the curve leaves and re-enters the domain; None
    otherwise); for an inner surface ``knot_lines`` (per inner direction, lists of
    :class:`KnotLine`) and ``cells`` (the outer cell of each inner cell).
    """

    fields = ("result", "breakpoints", "pieces", "parts", "knot_lines", "cells")

    @classmethod
    def _from_json(cls, out):
        kw = {"result": BSpline._from_json(out["result"])}
        if "breakpoints" in out:
            kw["breakpoints"] = [
                Breakpoint(
                    **{
                        **b,
                        "crossings": [Crossing(**c) for c in b.get("crossings", [])],
                        "param": tuple(b.get("param", ())),
                    }
                )
                for b in out["breakpoints"]
            ]
            kw["pieces"] = out.get("pieces")
            parts = out.get("parts")
            kw["parts"] = None if parts is None else [cls._from_json(p) for p in parts]
        if "knot_lines" in out:
            kw["knot_lines"] = [[KnotLine(**k) for k in line] for line in out["knot_lines"]]
            kw["cells"] = [tuple(c) for c in out.get("cells", [])]
        return cls(**kw)


def _method(method):
    if method not in ("product", "direct"):
        raise InputError(f'method: "{method}" is unknown (use "product" or "direct")')
    return method


def compose(outer, inner, method="product", *, clip=False, tol=1e-10):
    """The composition ``outer ∘ inner`` (Lasser 1991).

    * ``outer`` a :class:`Bezier` with K parameters and ``inner`` a :class:`Bezier` whose
      points have K coordinates: the exact :class:`Bezier` of degree (l_1 + ... + l_K)·N_j in
      each inner parameter (Theorems 1–4; rational when either side is).
    * ``outer`` a :class:`Triangle`: inner points with 2 cartesian coordinates (in the
      triangle's domain) or 3 barycentric ones; a :class:`Bezier` of degree n·N (Remark 1).
    * either side a :class:`BSpline`: the spline composition of §V, a
      :class:`SplineComposition` with the breakpoints, the continuity reached and the
      multiplicities. ``clip`` cuts an inner curve where it leaves the outer domain; ``tol``
      is the join defect below which a knot is treated as smoother than guaranteed.

    ``method`` is "product" (Bernstein arithmetic) or "direct" (Lasser's Corollary sums).

    >>> surface = Bezier([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])   # z = uv
    >>> curve = Bezier([[0, 0], [1, 1]])                                     # u = v = t
    >>> c = compose(surface, curve)
    >>> c.degree, c.control_points.tolist()
    ((2,), [[0.0, 0.0, 0.0], [0.5, 0.5, 0.0], [1.0, 1.0, 1.0]])
    """
    if type(outer) is Bezier and type(inner) is Bezier:
        # The common case first, without further checks in Python (the core checks).
        deg, pts, w = _core.tensor_compose(
            outer._degree, outer._flat, outer._flat_w, inner._degree, inner._flat,
            inner._flat_w, method,
        )
        return Bezier._from_parts(deg, pts, w)
    _method(method)
    if isinstance(outer, BSpline) or isinstance(inner, BSpline):
        for name, obj in (("outer", outer), ("inner", inner)):
            if not isinstance(obj, (Bezier, BSpline)):
                raise InputError(
                    f"{name}: a spline composition takes Bezier or BSpline maps, not "
                    f"{type(obj).__name__}"
                )
        text = json.dumps(
            {
                "outer": outer._json(),
                "inner": inner._json(),
                "method": method,
                "clip": bool(clip),
                "tol": float(tol),
            }
        )
        return SplineComposition._from_json(json.loads(_core.cli("compose", text)))
    if not isinstance(inner, Bezier):
        raise InputError(f"inner: expected a Bezier map, not {type(inner).__name__}")
    if isinstance(outer, Triangle):
        d = None if outer._domain is None else [tuple(r) for r in outer._domain.tolist()]
        deg, pts, w = _core.triangle_compose(
            outer._degree, outer._flat, outer._weights, d, list(inner._degree),
            inner._flat, inner._flat_w, method,
        )
        return Bezier._from_parts(deg, pts, w)
    if not isinstance(outer, Bezier):
        raise InputError(f"outer: expected a Bezier, BSpline or Triangle, not {type(outer).__name__}")
    deg, pts, w = _core.tensor_compose(
        list(outer._degree), outer._flat, outer._flat_w, list(inner._degree), inner._flat,
        inner._flat_w, method,
    )
    return Bezier._from_parts(deg, pts, w)


class JoinResult(_Record):
    """The C^r neighbour of a triangle (Farin's Theorem 5): ``result`` (a :class:`Triangle`
    over (P1, P2, P4)), ``determined`` (which ordinates C^r fixes, a bool array in ordinate
    order), ``u0`` (P4's barycentric coordinates in (P1, P2, P3)), ``free`` (the number of
    free ordinates, filled with the patch's own extension) and ``r``."""

    fields = ("result", "determined", "u0", "free", "r")


def join(patch, opposite, r):
    """The C^r neighbour of ``patch`` across its edge P1P2, over (P1, P2, P4) with P4 =
    ``opposite`` (docs/FORMATS.md §3.3). ``patch`` needs a domain.

    >>> t = Triangle([0.0, 0.0, 1.0], domain=[[0, 0], [1, 0], [0, 1]])   # f(x, y) = y
    >>> j = join(t, [0.5, -1.0], 1)
    >>> j.result.control_points.tolist(), j.free
    ([0.0, 0.0, -1.0], 0)
    """
    if not isinstance(patch, Triangle):
        raise InputError(f"patch: expected a Triangle, not {type(patch).__name__}")
    if patch._domain is None:
        raise InputError("patch: a join needs the patch's domain (P1, P2, P3)")
    o = float_array(opposite, "opposite")
    if o.shape != (2,):
        raise ShapeError(f"opposite: expected 2 coordinates, got shape {o.shape}")
    if isinstance(r, bool) or not isinstance(r, (int, np.integer)):
        raise InputError(f"r: expected an integer, got {r!r}")
    text = json.dumps({"patch": patch._json(), "opposite": o.tolist(), "r": int(r)})
    out = json.loads(_core.cli("join", text))
    res = out["result"]
    pts = np.asarray(res["points"], dtype=float).reshape(len(res["points"]), -1)
    w = res.get("weights")
    tri = Triangle._from_parts(
        int(res["degree"]), np.ascontiguousarray(pts),
        None if w is None else np.asarray(w, dtype=float),
        np.asarray(res["domain"], dtype=float), patch._scalar,
    )
    return JoinResult(
        result=tri,
        determined=np.asarray(out["determined"], dtype=bool),
        u0=np.asarray(out["u0"], dtype=float),
        free=int(out["free"]),
        r=int(out["r"]),
    )


class DimensionResult(_Record):
    """The dimension of S_n^r over a triangulation, with every field ``blossom dimension``
    reports (docs/FORMATS.md §6.6): ``dimension``, ``certainty``, ``certainty_method``,
    ``proven``, ``failure_probability_log2``, ``farin`` (Farin's count, or None),
    ``farin_formula``, ``farin_printed``, ``rho``, ``rho_printed``, ``lower_bound``,
    ``ordinates``, ``conditions``, ``rank``, ``triangles``, ``interior_vertices``,
    ``boundary_vertices``, ``interior_edges``, ``slopes``, ``determining_set`` (an array of
    positions) and ``notes``."""

    fields = (
        "dimension", "certainty", "certainty_method", "proven", "failure_probability_log2",
        "farin", "farin_formula", "farin_printed", "rho", "rho_printed", "lower_bound",
        "ordinates", "conditions", "rank", "triangles", "interior_vertices",
        "boundary_vertices", "interior_edges", "slopes", "determining_set", "notes",
    )


def dimension(points, triangles, degree, smoothness):
    """The dimension of the space S_n^r of piecewise polynomials of degree n = ``degree``
    and smoothness r = ``smoothness`` over the triangulation (exact rank).

    ``points`` may hold floats, ints, :class:`fractions.Fraction` or strings such as
    ``"1/3"``; every coordinate is taken exactly (floats as the doubles they are).

    >>> pts = [[0, 0], [1, 0], [0, 1], [Fraction(1, 3), Fraction(1, 3)]]
    >>> d = dimension(pts, [[0, 1, 3], [1, 2, 3], [2, 0, 3]], 3, 1)   # the Clough–Tocher split
    >>> d.dimension, d.proven
    (12, True)
    """
    pts = json_rows(points, "points", 2)
    tris = np.asarray(triangles)
    if tris.dtype.kind not in "iu" or tris.ndim != 2 or tris.shape[1:] != (3,):
        raise ShapeError(f"triangles: expected an integer array of shape (m, 3), got {tris.shape}")
    for name, v in (("degree", degree), ("smoothness", smoothness)):
        if isinstance(v, bool) or not isinstance(v, (int, np.integer)):
            raise InputError(f"{name}: expected an integer, got {v!r}")
    text = json.dumps(
        {
            "points": pts,
            "triangles": tris.tolist(),
            "degree": int(degree),
            "smoothness": int(smoothness),
        }
    )
    out = json.loads(_core.cli("dimension", text))
    out.pop("timing", None)
    if "determining_set" in out:
        out["determining_set"] = np.asarray(out["determining_set"], dtype=float).reshape(-1, 2)
    return DimensionResult(**out)

