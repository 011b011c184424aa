"""Independent reference evaluations (plain numpy / scipy) for the tests."""

from math import comb, factorial

import numpy as np


def bernstein(n, t):
    t = np.asarray(t, dtype=float)
    return np.stack([comb(n, i) * t**i * (1 - t) ** (n - i) for i in range(n + 1)], axis=-1)


def tensor_eval(points, u, weights=None):
    """Σ b_I B_I(u) over a net of shape (n1+1, ..., nK+1, dim), rational with weights."""
    points = np.asarray(points, dtype=float)
    k = points.ndim - 1
    w = np.ones(points.shape[:-1]) if weights is None else np.asarray(weights, dtype=float)
    hom = np.concatenate([points * w[..., None], w[..., None]], axis=-1)
    u = np.atleast_1d(np.asarray(u, dtype=float))
    out = hom
    for d in range(k):
        b = bernstein(points.shape[d] - 1, u[d])
        out = np.tensordot(b, out, axes=([0], [0]))
    return out[:-1] / out[-1]


def triangle_eval(n, ordinates, bary):
    """Σ b_ijk n!/(i!j!k!) u^i v^j w^k in the order of docs/FORMATS.md §3.2."""
    u, v, w = bary
    total = 0.0
    pos = 0
    for k in range(n + 1):
        for j in range(n - k + 1):
            i = n - j - k
            c = factorial(n) / (factorial(i) * factorial(j) * factorial(k))
            total = total + np.asarray(ordinates[pos], dtype=float) * c * u**i * v**j * w**k
            pos += 1
    return total


def triangle_multi_indices(n):
    return [(n - j - k, j, k) for k in range(n + 1) for j in range(n - k + 1)]
