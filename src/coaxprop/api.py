"""The Python entry point of CONTRACT.md: solve_case(path or dict) -> the JSON result as a dict."""
from __future__ import annotations

import math
import os
from dataclasses import replace

import numpy as np

from .cases import Case, load_case
from .coaxial import CoaxialOptions, CoaxialSolution, solve_coaxial
from .compressibility import MACH_LIMIT
from .results import case_result
from .rotor import Rotor
from .solver import RotorSolution, solve

TURBULENT_WAKE_WARNING = 0.05  # share of elements in the empirical band that earns a warning


def validity_warnings(s: RotorSolution) -> list[str]:
    """Where the model is stretched, said plainly."""
    out = []
    share = s.turbulent_wake_fraction
    if share > TURBULENT_WAKE_WARNING:
        out.append(f"rotor {s.rotor.name}: {100 * share:.0f} % of the blade elements are in the turbulent-wake "
                   f"or vortex-ring state, where momentum theory fails; their loads come from Buhl's "
                   f"empirical curve and are outside the model's validity")
    tip_mach = float(s.elements.mach.max())
    from .polars import AnalyticPolar

    if isinstance(s.rotor.polar, AnalyticPolar):
        if tip_mach > 0.8:
            out.append(f"rotor {s.rotor.name}: section Mach number reaches {tip_mach:.2f}; the analytic polar has "
                       f"no compressibility correction")
    elif tip_mach > MACH_LIMIT:
        out.append(f"rotor {s.rotor.name}: section Mach number reaches {tip_mach:.2f}; table polars are corrected "
                   f"by Prandtl-Glauert only up to M = {MACH_LIMIT:g} and model no drag rise")
    return out


def coaxial_options(case: Case, upper: Rotor) -> CoaxialOptions:
    """The case's coaxial options, with a required total_CT turned into newtons (one disk, the
    upper rotor's area and tip speed)."""
    c = case.coaxial
    if c.total_CT is None:
        return c.options
    R, omega = upper.radius, upper.omega
    thrust = c.total_CT * case.environment.density * math.pi * R**2 * (omega * R) ** 2
    return replace(c.options, thrust=thrust, thrust_key="total_CT")


def solve_case_objects(case: Case):
    """Solve every rotor of a parsed case: the coaxial pair coupled, the others alone.

    Returns (solutions in the case's rotor order, the CoaxialSolution or None, warnings)."""
    by_name = {r.name: r for r in case.rotors}
    coax = None
    solved = {}
    if case.coaxial is not None:
        up, low = by_name[case.coaxial.upper], by_name[case.coaxial.lower]
        coax = solve_coaxial(up, low, coaxial_options(case, up), case.flight, case.environment)
        solved[up.name], solved[low.name] = coax.upper, coax.lower
    for r in case.rotors:
        if r.name not in solved:
            solved[r.name] = solve(r, case.flight, case.environment)
    solutions = [solved[r.name] for r in case.rotors]
    warnings = [w for s in solutions for w in validity_warnings(s)]
    if coax is not None:
        warnings += coaxial_warnings(coax)
    return solutions, coax, warnings


def coaxial_warnings(c: CoaxialSolution) -> list[str]:
    out = []
    h = c.options.spacing / c.upper.rotor.radius
    if h > 1.0:
        out.append(f"coaxial spacing {h:.2f} R exceeds the range Landgrebe's hover wake was fitted for "
                   f"(wake ages up to about two revolutions); r_c is extrapolated")
    if np.any(c.wake_offset):
        out.append("oblique flight: the upper wake is skewed rigidly by the in-plane flow (docs/coaxial.md); "
                   "no double section at its edge")
    return out


def solve_case(case: str | os.PathLike | dict) -> dict:
    """Solve a case file (path) or a dict with the case file's structure.

    Returns a dict with the content of `coaxprop solve --json` (CONTRACT.md). Raises CaseError
    for bad input and ConvergenceError when the solution does not converge.
    """
    parsed = load_case(case)
    if parsed.wing is not None:  # a propeller behind a wing tip (wingtip.py)
        from .wingtip_result import solve_wingtip_case

        return solve_wingtip_case(parsed)
    solutions, coax, warnings = solve_case_objects(parsed)
    return case_result(solutions, warnings, coax)
