"""Blossom for Python: exact Bézier composition (Lasser 1991), Bézier triangles, C^r spline
spaces and Clough–Tocher interpolation (Farin 1980), computed by the Rust crate ``blossom``.

>>> from blossom_cagd import Bezier, compose
>>> surface = Bezier([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 1]]])
>>> compose(surface, Bezier([[0, 0], [1, 1]])).degree
(2,)
"""

from ._core import __version__
from ._errors import (
    BarycentricError,
    BlossomError,
    CountError,
    DegenerateError,
    DomainError,
    InputError,
    InternalError,
    NonFiniteError,
    ShapeError,
    TooLargeError,
    WeightError,
)
from ._geometry import (
    Breakpoint,
    BSpline,
    Bezier,
    Crossing,
    DimensionResult,
    JoinResult,
    KnotLine,
    SplineComposition,
    Triangle,
    compose,
    dimension,
    join,
)
from ._interpolate import CloughTocher2DInterpolator
from ._scene import Scene, render

__all__ = [
    "__version__",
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
    "CloughTocher2DInterpolator",
    "Scene",
    "render",
    "BlossomError",
    "ShapeError",
    "CountError",
    "NonFiniteError",
    "WeightError",
    "TooLargeError",
    "DegenerateError",
    "DomainError",
    "BarycentricError",
    "InputError",
    "InternalError",
]
