"""The Python entry point of CONTRACT.md: solve_case(path or dict) -> the JSON result as a dict."""
from __future__ import annotations

import os

from .cases import Case, load_case
from .compressibility import MACH_LIMIT
from .results import case_result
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


def solve_case_objects(case: Case) -> tuple[list[RotorSolution], list[str]]:
    """Solve every rotor of a parsed case; returns the solutions and validity warnings."""
    solutions = [solve(r, case.flight, case.environment) for r in case.rotors]
    warnings = [w for s in solutions for w in validity_warnings(s)]
    return solutions, warnings


def solve_case(case: str | os.PathLike | dict) -> dict:
    """Solve a case file (path) or a dict with the case file's structure.

    Returns a dict with the content of `coaxprop solve --json` (CONTRACT.md). Raises CaseError
    for bad input and ConvergenceError when the solution does not converge.
    """
    solutions, warnings = solve_case_objects(load_case(case))
    return case_result(solutions, warnings)
