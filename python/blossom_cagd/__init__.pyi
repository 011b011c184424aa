"""Type stubs of blossom_cagd (the public API)."""

from fractions import Fraction
from os import PathLike
from typing import Any, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__: list[str] = [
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

__version__: str

_Path = Union[str, PathLike[str]]
_Exact = Union[int, float, Fraction, str]
_Method = Literal["product", "direct"]

class BlossomError(ValueError): ...
class ShapeError(BlossomError): ...
class CountError(BlossomError): ...
class NonFiniteError(BlossomError): ...
class WeightError(BlossomError): ...
class TooLargeError(BlossomError): ...
class DegenerateError(BlossomError): ...
class DomainError(BlossomError): ...
class BarycentricError(BlossomError): ...
class InputError(BlossomError): ...
class InternalError(BlossomError): ...

class Bezier:
    def __init__(self, control_points: ArrayLike, weights: Optional[ArrayLike] = None) -> None: ...
    @property
    def degree(self) -> Tuple[int, ...]: ...
    @property
    def para_dim(self) -> int: ...
    @property
    def dim(self) -> int: ...
    @property
    def control_points(self) -> NDArray[np.float64]: ...
    @property
    def weights(self) -> Optional[NDArray[np.float64]]: ...
    @property
    def is_rational(self) -> bool: ...
    def evaluate(self, u: ArrayLike) -> NDArray[np.float64]: ...
    def __call__(self, u: ArrayLike) -> NDArray[np.float64]: ...
    def derivative(
        self, u: ArrayLike, orders: Union[int, Sequence[int]] = 1
    ) -> NDArray[np.float64]: ...

class BSpline:
    def __init__(
        self,
        degree: Union[int, Sequence[int]],
        knots: Union[ArrayLike, Sequence[ArrayLike]],
        control_points: ArrayLike,
        weights: Optional[ArrayLike] = None,
    ) -> None: ...
    @property
    def degree(self) -> Tuple[int, ...]: ...
    @property
    def knots(self) -> Tuple[NDArray[np.float64], ...]: ...
    @property
    def para_dim(self) -> int: ...
    @property
    def dim(self) -> int: ...
    @property
    def control_points(self) -> NDArray[np.float64]: ...
    @property
    def weights(self) -> Optional[NDArray[np.float64]]: ...
    @property
    def is_rational(self) -> bool: ...
    @property
    def domain(self) -> Tuple[Tuple[float, float], ...]: ...
    def evaluate(self, u: ArrayLike) -> NDArray[np.float64]: ...
    def __call__(self, u: ArrayLike) -> NDArray[np.float64]: ...
    def derivative(
        self, u: ArrayLike, orders: Union[int, Sequence[int]] = 1
    ) -> NDArray[np.float64]: ...

class Triangle:
    def __init__(
        self,
        control_points: ArrayLike,
        weights: Optional[ArrayLike] = None,
        domain: Optional[ArrayLike] = None,
    ) -> None: ...
    @property
    def degree(self) -> int: ...
    @property
    def dim(self) -> int: ...
    @property
    def control_points(self) -> NDArray[np.float64]: ...
    @property
    def weights(self) -> Optional[NDArray[np.float64]]: ...
    @property
    def domain(self) -> Optional[NDArray[np.float64]]: ...
    def evaluate(self, bary: ArrayLike) -> NDArray[np.float64]: ...
    def __call__(self, bary: ArrayLike) -> NDArray[np.float64]: ...
    def barycentric(self, xy: ArrayLike) -> NDArray[np.float64]: ...
    def evaluate_at(self, xy: ArrayLike) -> NDArray[np.float64]: ...
    def elevate(self, r: int = 1) -> Triangle: ...
    def subdivide(self, u: ArrayLike) -> Tuple[Triangle, Triangle, Triangle]: ...
    def blossom(self, args: ArrayLike) -> Union[float, NDArray[np.float64]]: ...

class _Record:
    fields: Tuple[str, ...]
    def as_dict(self) -> dict[str, Any]: ...

class Crossing(_Record):
    direction: int
    knot: float
    root_multiplicity: int
    outer_continuity: int

class Breakpoint(_Record):
    t: float
    continuity: int
    guaranteed: int
    multiplicity: int
    inner_continuity: Optional[int]
    crossings: list[Crossing]
    param: Tuple[float, ...]

class KnotLine(_Record):
    t: float
    continuity: int
    guaranteed: int
    multiplicity: int

class SplineComposition(_Record):
    result: BSpline
    breakpoints: list[Breakpoint]
    pieces: int
    parts: Optional[list[SplineComposition]]
    knot_lines: list[list[KnotLine]]
    cells: list[Tuple[int, ...]]

class JoinResult(_Record):
    result: Triangle
    determined: NDArray[np.bool_]
    u0: NDArray[np.float64]
    free: int
    r: int

class DimensionResult(_Record):
    dimension: int
    certainty: str
    certainty_method: str
    proven: bool
    failure_probability_log2: Optional[float]
    farin: Optional[int]
    farin_formula: str
    farin_printed: Optional[int]
    rho: int
    rho_printed: int
    lower_bound: Optional[int]
    ordinates: int
    conditions: int
    rank: int
    triangles: int
    interior_vertices: int
    boundary_vertices: int
    interior_edges: int
    slopes: list[dict[str, int]]
    determining_set: NDArray[np.float64]
    notes: list[str]

@overload
def compose(
    outer: Union[Bezier, Triangle], inner: Bezier, method: _Method = ..., *, clip: bool = ...,
    tol: float = ...
) -> Bezier: ...
@overload
def compose(
    outer: Union[Bezier, BSpline], inner: Union[Bezier, BSpline], method: _Method = ..., *,
    clip: bool = ..., tol: float = ...
) -> Union[Bezier, SplineComposition]: ...
def join(patch: Triangle, opposite: ArrayLike, r: int) -> JoinResult: ...
def dimension(
    points: Sequence[Sequence[_Exact]], triangles: ArrayLike, degree: int, smoothness: int
) -> DimensionResult: ...

class CloughTocher2DInterpolator:
    points: NDArray[np.float64]
    values: NDArray[Any]
    grad: NDArray[Any]
    fill_value: Any
    is_complex: bool
    def __init__(
        self,
        points: Any,
        values: ArrayLike,
        fill_value: Any = ...,
        tol: float = 1e-6,
        maxiter: int = 400,
        rescale: bool = False,
        *,
        scheme: Literal["c1", "c2"] = "c1",
        edge: Literal["centroid-linear", "normal-linear"] = "centroid-linear",
        gradients: Optional[ArrayLike] = None,
        triangles: Optional[ArrayLike] = None,
        gradient_method: Literal["global", "local"] = "global",
        c2_joins: Literal["guarded", "strict"] = "guarded",
    ) -> None: ...
    @property
    def triangles(self) -> NDArray[np.int64]: ...
    @property
    def simplices(self) -> NDArray[np.int64]: ...
    @property
    def c1_edges(self) -> list[Tuple[int, int]]: ...
    def __call__(self, *args: ArrayLike) -> NDArray[Any]: ...
    def gradient(self, *args: ArrayLike) -> NDArray[Any]: ...

_Format = Literal["png", "svg", "text"]
_View = Literal["auto", "surface", "domain"]

class Scene:
    document: dict[str, Any]
    def __init__(self, document: dict[str, Any]) -> None: ...
    @classmethod
    def from_json(cls, text: str) -> Scene: ...
    @classmethod
    def load(cls, path: _Path) -> Scene: ...
    def to_json(self) -> str: ...
    def save(self, path: _Path) -> None: ...
    @classmethod
    def of(
        cls,
        surfaces: Sequence[Union[Bezier, BSpline, Triangle]] = (),
        curves: Sequence[Union[Bezier, BSpline]] = (),
        title: str = "",
        caption: str = "",
        volumes: Sequence[Tuple[Bezier, Sequence[Bezier]]] = (),
    ) -> Scene: ...
    def render(
        self,
        format: _Format = "png",
        path: Optional[_Path] = None,
        *,
        size: Tuple[int, int] = (960, 640),
        view: _View = "auto",
        titles: bool = True,
    ) -> bytes: ...

def render(
    scene: Union[Scene, dict[str, Any], str],
    format: _Format = "png",
    path: Optional[_Path] = None,
    *,
    size: Tuple[int, int] = (960, 640),
    view: _View = "auto",
    titles: bool = True,
) -> bytes: ...
