"""The Python entry point of docs/interface.md: solve_case(path or dict) -> the JSON result as a dict."""
from __future__ import annotations

import os
from typing import Any

from coaxprop.case.parse import load_case
from coaxprop.case.solve import CaseSolution, solve_parsed
from coaxprop.report.results import case_result, check_finite, vortex_rotor_result
from coaxprop.report.wingtip import wing_result, wingtip_result


def solve_case(case: str | os.PathLike[str] | dict[str, Any]) -> dict[str, Any]:
    """Solve a case (single rotor, coaxial pair or wingtip propeller) and return its JSON result.

    The case is read, checked and solved by the one case dispatcher that ``coaxprop solve`` and
    ``coaxprop sweep`` use, so the numbers are those of the command line to the last bit.

    Parameters
    ----------
    case : str, os.PathLike or dict
        A case file (TOML) or a dict with the case file's structure (docs/interface.md lists
        every key with its unit).

    Returns
    -------
    dict
        The content of ``coaxprop solve --json``: per rotor thrust_N [N], torque_Nm [N m],
        power_W [W], the coefficients and the spanwise loads; the coaxial pair's and the wing's
        results where the case has them; the validity warnings (docs/interface.md gives every
        field with its unit). Every number in it is finite.

    Raises
    ------
    CaseError
        For bad input, naming the key and the value (the CLI's exit code 2).
    ConvergenceError
        When a rotor's elements, the coaxial iteration or a trim do not converge.
    """
    result = solution_result(solve_parsed(load_case(case)))
    check_finite(result)
    return result


def solution_result(sol: CaseSolution) -> dict:
    """The JSON result of a solved case: every rotor, the coaxial pair, and for a case with a
    [wing] the wing, its vortex and the propeller with and without it (report/wingtip.py)."""
    result = case_result(list(sol.rotors), list(sol.warnings), sol.coaxial, sol.trims)
    for name, (induction, v) in (sol.vortex or {}).items():
        result["rotors"][name]["induction"] = "vortex_wake"
        result["rotors"][name]["vortex_wake"] = vortex_rotor_result(induction, v)
    if sol.wingtip is not None:
        result["wing"] = wing_result(sol.wingtip)
        result["wingtip"] = wingtip_result(sol.wingtip)
        result["wingtip"]["equal_thrust"] = sol.equal_thrust
    return result
