"""The exceptions of blossom_cagd: one ``ValueError`` subclass per kind of bad input.

Every message is one line and names the argument and, where there is one, the index
(``points[3][1]: not finite``).
"""

__all__ = [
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


class BlossomError(ValueError):
    """The base class of every error blossom_cagd raises."""


class ShapeError(BlossomError):
    """An array of the wrong shape, or objects whose shapes do not fit together."""


class CountError(BlossomError):
    """A list with the wrong number of entries (control points, weights, knots, ...)."""


class NonFiniteError(BlossomError):
    """A NaN or an infinity where a finite number is needed."""


class WeightError(BlossomError):
    """A weight that is zero or negative, or a rational map whose weight vanishes."""


class TooLargeError(BlossomError):
    """A degree or size above the documented limits."""


class DegenerateError(BlossomError):
    """Degenerate geometry: collinear triangle vertices, repeated points, ..."""


class DomainError(BlossomError):
    """A point or parameter outside the domain where the operation is defined."""


class BarycentricError(BlossomError):
    """Barycentric coordinates that do not sum to 1."""


class InputError(BlossomError):
    """An argument that is invalid for another reason (unknown option, bad type, ...)."""


class InternalError(BlossomError):
    """A failure inside the native code (a bug): the computation was stopped and reported."""
