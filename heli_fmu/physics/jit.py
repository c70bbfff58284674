"""The one switch for compiling the physics: numba's njit with an on-disk cache.

Set ``HELI_FMU_NO_JIT=1`` (or numba's own ``NUMBA_DISABLE_JIT=1``) to run the very same
functions as plain Python, for debugging and for the test that compares the two.
"""

from __future__ import annotations

import os

JIT_DISABLED = os.environ.get("HELI_FMU_NO_JIT", "") not in ("", "0")

if JIT_DISABLED:
    def njit(*args, **kwargs):
        if len(args) == 1 and callable(args[0]) and not kwargs:
            return args[0]
        return lambda f: f
else:
    import numba

    def njit(*args, **kwargs):
        kwargs.setdefault("cache", True)
        kwargs.setdefault("fastmath", False)
        kwargs.setdefault("error_model", "numpy")
        if len(args) == 1 and callable(args[0]):
            return numba.njit(**kwargs)(args[0])
        return numba.njit(*args, **kwargs)
