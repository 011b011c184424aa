"""Type stubs of the native module (private; see the Rust sources under python/src)."""

from typing import Optional, Sequence, Tuple, final

import numpy as np
from numpy.typing import NDArray

__all__ = [
    "__version__",
    "tensor_eval",
    "tensor_compose",
    "tensor_compose_repeat",
    "bspline_eval",
    "triangle_eval",
    "triangle_elevate",
    "triangle_subdivide",
    "triangle_blossom",
    "triangle_compose",
    "cli",
    "render_scene",
    "panic_for_test",
    "num_threads",
    "CloughTocherCore",
]
__version__: str

_F1 = NDArray[np.float64]
_Composed = Tuple[list[int], NDArray[np.float64], Optional[NDArray[np.float64]]]

def tensor_eval(
    degree: Sequence[int], points: _F1, weights: Optional[_F1], u: _F1,
    orders: Optional[Sequence[int]] = None,
) -> _F1: ...
def tensor_compose(
    outer_degree: Sequence[int], outer_points: _F1, outer_weights: Optional[_F1],
    inner_degree: Sequence[int], inner_points: _F1, inner_weights: Optional[_F1], method: str,
) -> _Composed: ...
def tensor_compose_repeat(
    outer_degree: Sequence[int], outer_points: _F1, inner_degree: Sequence[int],
    inner_points: _F1, repeat: int,
) -> float: ...
def bspline_eval(
    degrees: Sequence[int], knots: Sequence[Sequence[float]], points: _F1,
    weights: Optional[_F1], u: _F1, orders: Optional[Sequence[int]] = None,
) -> _F1: ...
def triangle_eval(degree: int, points: _F1, weights: Optional[_F1], bary: _F1) -> _F1: ...
def triangle_elevate(
    degree: int, points: _F1, weights: Optional[_F1], r: int
) -> Tuple[_F1, _F1]: ...
def triangle_subdivide(
    degree: int, points: _F1, weights: Optional[_F1], u: Sequence[float]
) -> list[Tuple[_F1, _F1]]: ...
def triangle_blossom(
    degree: int, points: _F1, weights: Optional[_F1], args: _F1
) -> list[float]: ...
def triangle_compose(
    degree: int, points: _F1, weights: Optional[_F1],
    domain: Optional[Sequence[Tuple[float, float]]], inner_degree: Sequence[int],
    inner_points: _F1, inner_weights: Optional[_F1], method: str,
) -> _Composed: ...
def cli(command: str, text: str) -> str: ...
def render_scene(
    text: str, format: str = "png", width: int = 960, height: int = 640, view: str = "auto",
    titles: bool = True,
) -> bytes: ...
def panic_for_test() -> None: ...
def num_threads() -> int: ...

@final
class CloughTocherCore:
    def __new__(
        cls, points: _F1, values: _F1, triangles: Optional[NDArray[np.int64]],
        gradients: Optional[_F1], scheme: str, edge: str, gradient_method: str,
        c2_joins: str,
    ) -> CloughTocherCore: ...
    def evaluate(
        self, xi: _F1, fill: float, gradients: bool
    ) -> Tuple[_F1, Optional[_F1]]: ...
    def vertex_gradients(self) -> _F1: ...
    def triangles(self) -> NDArray[np.int64]: ...
    def c1_edges(self) -> list[Tuple[int, int]]: ...
    def estimate(self) -> str: ...
