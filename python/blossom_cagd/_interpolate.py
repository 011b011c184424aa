"""``CloughTocher2DInterpolator``: scattered-data interpolation on the Clough–Tocher split."""

import numpy as np

from . import _core
from ._convert import float_array
from ._errors import InputError, ShapeError

__all__ = ["CloughTocher2DInterpolator"]


def _coords(points, ndim=2):
    """Points (..., ndim) from an array or from a tuple of coordinate arrays (x, y)."""
    if isinstance(points, tuple) and len(points) == 1:
        points = points[0]
    if isinstance(points, tuple):
        parts = np.broadcast_arrays(*[np.asarray(p) for p in points])
        out = np.empty(parts[0].shape + (len(parts),), dtype=np.result_type(*parts, float))
        for j, p in enumerate(parts):
            out[..., j] = p
        return out
    a = np.asanyarray(points)
    if a.ndim == 1:
        a = a.reshape(-1, ndim)
    return a


class CloughTocher2DInterpolator:
    """A piecewise cubic, C¹ (or sextic, C²) interpolant of scattered 2-D data: a drop-in for
    ``scipy.interpolate.CloughTocher2DInterpolator``.

    Parameters as scipy's:

    * ``points``: (n, 2) data points, a tuple (x, y) of coordinate arrays, or a triangulation
      object with ``points`` and ``simplices`` (``scipy.spatial.Delaunay``), whose
      triangles are then used.
    * ``values``: (n, ...) data values, real or complex.
    * ``fill_value``: the value outside the triangulation (NaN by default).
    * ``tol``, ``maxiter``: accepted for compatibility and checked (positive); Blossom
      solves the global gradient system by conjugate gradients to a relative residual of
      1e-15, which is tighter than any ``tol`` scipy users pass.
    * ``rescale``: rescale the points to the unit square first (gradients, in ``grad``,
      are then with respect to the rescaled coordinates, as in scipy).

    Blossom's keywords:

    * ``scheme``: ``"c1"`` (the cubic C¹ split, Farin's Fig. 9; the default) or ``"c2"``
      (the sextic C² split);
    * ``edge``: the C¹ rule for the cross-edge derivative, ``"centroid-linear"`` (affine
      invariant, the default) or ``"normal-linear"``;
    * ``gradients``: (n, 2) or (n, ..., 2) vertex gradients to use instead of estimating
      them; ``gradient_method``: ``"global"`` (minimum energy, as scipy) or ``"local"``;
    * ``triangles``: an (m, 3) integer array, the mesh to use instead of the Delaunay
      triangulation;
    * ``c2_joins``: ``"guarded"`` or ``"strict"`` (C² scheme, docs/FORMATS.md §6.5).

    Call it with query points of any shape (..., 2), or with x and y separately; the result
    has shape (...,) + values.shape[1:]. :meth:`gradient` gives the gradients.

    >>> import numpy as np
    >>> pts = np.array([[0, 0], [1, 0], [0, 1], [1, 1], [0.4, 0.6]])
    >>> ip = CloughTocher2DInterpolator(pts, 1 + 2 * pts[:, 0] - pts[:, 1])
    >>> bool(np.allclose(ip([[0.5, 0.5], [0.2, 0.1]]), [1.5, 1.3]))
    True
    >>> bool(np.allclose(ip.gradient([0.5, 0.5]), [[2.0, -1.0]]))
    True
    >>> bool(np.isnan(ip(2.0, 2.0)))
    True
    """

    def __init__(self, points, values, fill_value=np.nan, tol=1e-6, maxiter=400,
                 rescale=False, *, scheme="c1", edge="centroid-linear", gradients=None,
                 triangles=None, gradient_method="global", c2_joins="guarded"):
        if hasattr(points, "simplices") and hasattr(points, "points"):
            if rescale:
                raise ValueError(
                    "Rescaling is not supported when passing a Delaunay triangulation as "
                    "``points``."
                )
            if triangles is None:
                triangles = np.asarray(points.simplices)
            points = np.asarray(points.points)
        pts = _coords(points)
        pts = float_array(pts, "points")
        if pts.ndim != 2 or pts.shape[1] != 2:
            raise ShapeError(f"points: expected shape (n, 2), got {pts.shape}")
        if not (np.isscalar(tol) and tol > 0):
            raise InputError(f"tol: {tol!r} is not a positive number")
        if not (int(maxiter) == maxiter and maxiter >= 1):
            raise InputError(f"maxiter: {maxiter!r} is not a positive integer")
        vals = np.asarray(values)
        if vals.dtype.kind == "O":
            raise InputError("values: object arrays are not accepted")
        if vals.ndim == 0 or vals.shape[0] != pts.shape[0]:
            raise ShapeError(
                f"values: expected {pts.shape[0]} values (one per point), got shape {vals.shape}"
            )
        self.is_complex = np.issubdtype(vals.dtype, np.complexfloating)
        self.values = np.asarray(vals, dtype=complex if self.is_complex else float)
        self.values_shape = self.values.shape[1:]
        self.fill_value = fill_value
        self.tol, self.maxiter = tol, int(maxiter)
        self.scheme, self.edge = scheme, edge
        self.gradient_method, self.c2_joins = gradient_method, c2_joins
        self.rescale = bool(rescale)
        self.points = pts
        if self.rescale:
            self.offset = pts.min(axis=0)
            scale = (pts - self.offset).max(axis=0)
            scale[~(scale > 0)] = 1.0
            self.scale = scale
        else:
            self.offset, self.scale = np.zeros(2), np.ones(2)
        self._scaled = np.ascontiguousarray((pts - self.offset) / self.scale)
        if triangles is not None:
            t = np.asarray(triangles)
            if t.dtype.kind not in "iu" or t.ndim != 2 or t.shape[1:] != (3,):
                raise ShapeError(f"triangles: expected an integer array (m, 3), got {t.shape}")
            triangles = np.ascontiguousarray(t, dtype=np.int64)
        self._triangles_in = triangles
        if gradients is not None:
            g = np.asarray(gradients)
            k = int(np.prod(self.values_shape, dtype=int))
            if g.dtype.kind not in "iufc" or g.size != pts.shape[0] * k * 2 or g.shape[-1] != 2:
                raise ShapeError(
                    f"gradients: expected shape {(pts.shape[0],) + self.values_shape + (2,)}, "
                    f"got {g.shape}"
                )
            g = g.reshape(pts.shape[0], -1, 2) * self.scale
            self.grad = g.astype(complex if self.is_complex else float)
        else:
            self.grad = None
        self._build()

    def _columns(self):
        flat = self.values.reshape(self.values.shape[0], -1)
        if self.is_complex:
            return np.ascontiguousarray(np.column_stack([flat.real, flat.imag]), dtype=float)
        return np.ascontiguousarray(flat, dtype=float)

    def _grad_columns(self, g):
        if self.is_complex:
            return np.ascontiguousarray(np.concatenate([g.real, g.imag], axis=1), dtype=float)
        return np.ascontiguousarray(g, dtype=float)

    def _build(self):
        cols = self._columns()
        given = None if self.grad is None else self._grad_columns(self.grad)
        self._core = _core.CloughTocherCore(
            self._scaled, cols, self._triangles_in, given, self.scheme, self.edge,
            self.gradient_method, self.c2_joins,
        )
        g = self._core.vertex_gradients()
        if self.is_complex:
            k = g.shape[1] // 2
            g = g[:, :k] + 1j * g[:, k:]
        self.grad = g
        self._grad_used = g.copy()

    @property
    def triangles(self):
        """The triangles used, (m, 3), counter-clockwise."""
        return self._core.triangles()

    simplices = triangles

    @property
    def c1_edges(self):
        """The edges the C² guard joined only C¹ (empty for C¹ and ``c2_joins="strict"``)."""
        return [tuple(e) for e in self._core.c1_edges()]

    def _evaluate(self, args, want_gradient):
        if self.grad.shape != self._grad_used.shape:
            raise ShapeError(f"grad: expected shape {self._grad_used.shape}, got {self.grad.shape}")
        if not np.array_equal(self.grad, self._grad_used):
            self._build_with(self.grad)
        xi = _coords(args)
        if xi.shape[-1] != 2:
            raise ShapeError(f"xi: expected points with 2 coordinates, got shape {xi.shape}")
        shape = xi.shape[:-1]
        q = float_array(xi, "xi", finite=False).reshape(-1, 2)
        if self.rescale:
            q = np.ascontiguousarray((q - self.offset) / self.scale)
        fill = complex(self.fill_value) if self.is_complex else float(self.fill_value)
        v, g = self._core.evaluate(q, np.nan if self.is_complex else fill, want_gradient)
        if self.is_complex:
            k = v.shape[1] // 2
            v = v[:, :k] + 1j * v[:, k:]
            if g is not None:
                g = g[:, :k] + 1j * g[:, k:]
            if fill == fill:  # fill outside points (NaN is the default already)
                outside = np.isnan(v.real)
                v[outside] = fill
                if g is not None:
                    g[outside] = fill
        return v, g, shape

    def _build_with(self, g):
        self.grad = np.asarray(g)
        self._build()

    def __call__(self, *args):
        """Values at the query points: an array (..., 2), or x and y separately."""
        v, _, shape = self._evaluate(args, False)
        return v.reshape(shape + self.values_shape)

    def gradient(self, *args):
        """The gradients at the query points (an array (..., 2), or x and y separately),
        with respect to the original (not rescaled) coordinates: shape
        (...,) + values.shape[1:] + (2,); ``fill_value`` outside the triangulation."""
        _, g, shape = self._evaluate(args, True)
        if self.rescale:
            g = g / self.scale
        return g.reshape(shape + self.values_shape + (2,))

    def __getstate__(self):
        state = self.__dict__.copy()
        del state["_core"]
        return state

    def __setstate__(self, state):
        self.__dict__.update(state)
        given = self.grad
        self.grad = given
        self._build()
