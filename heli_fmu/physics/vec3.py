"""Three-vectors as tuples (x, y, z): small, allocation-free helpers for the kernels."""

from __future__ import annotations

from .jit import njit


@njit
def add(a, b):
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


@njit
def sub(a, b):
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


@njit
def scale(k, a):
    return (k * a[0], k * a[1], k * a[2])


@njit
def axpy(k, a, b):
    """k a + b."""
    return (k * a[0] + b[0], k * a[1] + b[1], k * a[2] + b[2])


@njit
def dot(a, b):
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


@njit
def cross(a, b):
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


@njit
def rot_y(c, s, a):
    """Components in axes turned about y by the angle with cosine c and sine s (the shaft
    tilt: body to hub axes with s = -sin(tilt), hub to body with s = +sin(tilt))."""
    return (c * a[0] - s * a[2], a[1], s * a[0] + c * a[2])
