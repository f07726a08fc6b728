"""A compiled copy of the section root find (Numba), for the analytic polar.

The same residual, brackets, first guess and Chandrupatla iteration as bemt.py, written per
element so each element iterates only as long as it needs and no temporaries are made: one
50-section operating point costs tens of microseconds instead of hundreds. bemt.py remains the
reference: the NumPy path gives the same roots to the root tolerance (tests compare them), and it
is used whenever Numba is not installed, the polar is not the analytic one, or COAXPROP_KERNEL=numpy.
Compiled functions are cached on disk (Numba's cache), so only the first run on a machine compiles.
"""
from __future__ import annotations

import math
import os

import numpy as np

_compiled = None
_tried = False
_mode = None  # None: from the environment (COAXPROP_KERNEL = auto | numpy), else set_mode's


def set_mode(mode) -> None:
    """'auto' (use the compiled kernel where it applies) or 'numpy' (always the reference path).
    Every command uses the same path, so `solve` and `sweep` give the same numbers to the bit."""
    global _mode
    _mode = mode


def get_mode():
    """The mode set by set_mode, or None (then COAXPROP_KERNEL decides)."""
    return _mode


def available() -> bool:
    """Whether the compiled kernel can be used (Numba importable, not switched off)."""
    global _compiled, _tried
    mode = _mode or os.environ.get("COAXPROP_KERNEL", "auto")
    if mode == "numpy":
        return False
    if not _tried:
        _tried = True
        try:
            from . import _numba_kernel

            _compiled = (_numba_kernel.solve, _numba_kernel.solve_parallel)
        except Exception:  # no Numba, or it cannot compile here: the NumPy path does the work
            _compiled = None
    return _compiled is not None


PARALLEL_ABOVE = 20000  # elements from which the roots are found on all cores


def solve_roots(r, chord, pitch, ux, ut, blades, radius, hub_radius, tip_loss, hub_loss, polar, xtol,
                maxiter, phi_guess=None):
    """Roots phi [rad] and convergence flags of flat element arrays (bemt.py's problem); large
    problems are spread over the cores (the same roots, bit for bit)."""
    guess = np.empty(0) if phi_guess is None else np.ascontiguousarray(phi_guess, dtype=float)
    params = np.array([polar.cl_alpha, polar.alpha0, polar.cl_max, polar.cl_min, polar.cd0, polar.cd1,
                       polar.cd2, polar.cd_max], dtype=float)
    fn = _compiled[1] if r.size > PARALLEL_ABOVE else _compiled[0]
    return fn(r, chord, pitch, ux, ut, float(blades), float(radius), float(hub_radius),
                     bool(tip_loss), bool(hub_loss), params, float(xtol), int(maxiter), guess)
