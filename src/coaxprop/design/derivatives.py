"""Exact derivatives of a case's results with respect to its inputs: `derivatives(case, of, wrt)`
(docs/design.md section 1).

The case is solved by the one case dispatcher (as `solve_case`). Each rotor's loads are then
differentiated exactly at the converged state (core/sensitivity.py: every element's residual
differentiated at its root, the implicit function theorem on a diagonal system), the outputs'
formulas (core/metrics.py) are evaluated on dual numbers (design/dual.py) over the inputs, and a
rotor's own trim q(x, u) = q_req is differentiated likewise:

    dx/du = -(dq/dx)^-1 dq/du,      dO/du = dO/du|_x + dO/dx dx/du,

so a trimmed rotor's derivatives include the trim's response. No finite differences anywhere.
"""
from __future__ import annotations

import math
import os
from typing import Any

import numpy as np

from coaxprop.api import solution_result
from coaxprop.case.parse import parse_case, read_case_data
from coaxprop.case.solve import solve_parsed
from coaxprop.core.dual import Dual
from coaxprop.core.inflow import FlightState
from coaxprop.core.sensitivity import rotor_sensitivity
from coaxprop.core.solver import RotorSolution
from coaxprop.design.coupled import coaxial_duals
from coaxprop.design.directions import DEG, RPM, output_duals, velocity_tangent
from coaxprop.design.paths import Input, cd_max_chord_slope, parse_input, parse_output, rotor_tables, station_weights
from coaxprop.design.skewed import skewed_rotor_duals
from coaxprop.errors import CaseError
from coaxprop.report.results import check_finite


def derivatives(case: str | os.PathLike[str] | dict[str, Any], of, wrt) -> dict[str, Any]:
    """The result of a case and the exact derivatives of some of its outputs.

    Parameters
    ----------
    case : str, os.PathLike or dict
        A case file or a case dict, as for ``solve_case``.
    of : sequence of str
        Output paths into the JSON result: ``rotors.NAME.thrust_N`` [N], ``rotors.NAME.power_W`` [W],
        ``rotors.NAME.torque_Nm`` [N m], ``rotors.NAME.eta``, ``rotors.NAME.FM``, the coefficients,
        ``rotors.NAME.hub.H_N`` (and ``Y_N``, ``Mx_Nm``, ``My_Nm``), ``rotors.NAME.rpm`` and
        ``collective_deg`` (of a trimmed rotor), ``total.thrust_N``, ``total.power_W``,
        ``total.net_torque_Nm``.
    wrt : sequence of str
        Input paths as ``coaxprop sweep --vary`` names them: ``rotor.NAME.rpm`` [1/min],
        ``rotor.NAME.collective_deg`` [deg], ``rotor.NAME.sections.twist_deg`` [deg] and
        ``rotor.NAME.sections.chord_R`` [-] or ``chord_m`` [m] (every given station, or one as
        ``twist_deg[3]``), ``rotor.NAME.trim.thrust_N`` (a trim's target, likewise torque_Nm,
        power_W), ``flight.velocity_m_s`` [m/s], ``flight.inflow_angle_deg`` [deg].

    Returns
    -------
    dict
        ``{"result": <the solve_case result>, "d": {OF: {WRT: value}}}``: each value the derivative
        in the outputs' and inputs' units (per deg for angles); a list with one value per station
        for a whole section column.

    Raises
    ------
    CaseError
        For an unknown or undefined output or input (naming "of" or "wrt"), a case whose derivatives
        are not available (a coaxial pair or a wing: "coaxial", "wing"; a swept blade or a polar
        without slopes: the rotor's key; a skewed-wake inflow gradient in oblique flow:
        rotor.NAME.inflow_gradient), and every refusal of ``solve_case``.
    ConvergenceError
        As ``solve_case``.
    """
    of, wrt = _names(of, "of"), _names(wrt, "wrt")
    data, base_dir, source = read_case_data(case)
    parsed = parse_case(data, base_dir=base_dir, source=source)
    if parsed.vortex:
        name = parsed.vortex[0][0]
        raise CaseError(f"rotor.{name}.induction", "derivatives of a rotor in its vortex wake are not available; "
                        "they are of blade element momentum theory (got induction = \"vortex_wake\")")
    if parsed.coaxial is not None and parsed.coaxial.options.interference != "momentum":
        raise CaseError("coaxial.interference", "derivatives of the vortex-wake coupling are not available; "
                        f"they are of the momentum coupling (got {parsed.coaxial.options.interference!r})")
    trims = dict(parsed.trims)
    inputs = [parse_input(k, data, trims) for k in wrt]
    if parsed.wing is not None:
        for inp in inputs:
            if inp.rotor is None:
                raise CaseError("wrt", f"{inp.key!r}: in a wingtip case the wing and its tip vortex change with the "
                                "flight state, and those derivatives are not available; the propeller's own inputs "
                                "(rpm, collective, sections) have them")
    sol = solve_parsed(parsed)
    for rs in sol.rotors:
        if rs.rotor.inflow_gradient != "none" and rs.wake_skew > 0.0 and (parsed.coaxial is not None
                                                                          or parsed.wing is not None):
            raise CaseError(f"rotor.{rs.rotor.name}.inflow_gradient", "the skewed wake's inflow gradient of a "
                            "rotor in a coaxial pair or behind a wing has no derivatives yet; a rotor alone has them "
                            f"(got {rs.rotor.inflow_gradient!r} at a skew angle of "
                            f"{math.degrees(rs.wake_skew):.3g} deg)")
    result = solution_result(sol)
    check_finite(result)
    outputs = [parse_output(k, result) for k in of]
    columns = _columns(inputs)
    n_user = columns[-1].stop if columns else 0
    trimmed = [name for name, _ in parsed.trims]
    n = n_user + len(trimmed)
    tables = rotor_tables(data)
    if parsed.coaxial is not None:
        duals = coaxial_duals(parsed, sol, inputs, columns, n_user, tables)
        coaxial = duals.pop("coaxial")
        n = n_user
        for s in sol.rotors:  # the case's other rotors, alone (a coaxial case has no rotor trims)
            if s.rotor.name not in duals:
                duals[s.rotor.name] = rotor_duals(s, parsed.flight, inputs, columns, n, tables[s.rotor.name], None,
                                                  None)
        duals = {s.rotor.name: duals[s.rotor.name] for s in sol.rotors}
    else:
        coaxial = {}
        duals = {s.rotor.name: rotor_duals(s, parsed.flight, inputs, columns, n, tables[s.rotor.name],
                                           trimmed.index(s.rotor.name) + n_user if s.rotor.name in trims else None,
                                           trims[s.rotor.name].by if s.rotor.name in trims else None)
                 for s in sol.rotors}
    wingtip = {}
    if sol.wingtip is not None:  # the propeller in the vortex (its duals above) and alone; the vortex is fixed
        ws = sol.wingtip
        name = ws.with_vortex.rotor.name
        iso = rotor_duals(ws.isolated, parsed.flight, inputs, columns, n, tables[name], None, None)
        wingtip = {"wingtip.isolated": iso, "wingtip.change": _changes(duals[name], iso)}
    if trimmed:
        _eliminate_trims(duals, parsed.trims, inputs, columns, n_user)
    totals = {"thrust_N": sum((d["thrust_N"] for d in duals.values()), Dual.of(0.0, n)),
              "power_W": sum((d["power_W"] for d in duals.values()), Dual.of(0.0, n)),
              "net_torque_Nm": sum((d["torque_Nm"] if s.rotor.rotation == "ccw" else -d["torque_Nm"]
                                    for s, d in zip(sol.rotors, duals.values())), Dual.of(0.0, n))}
    d: dict[str, dict[str, Any]] = {}
    for key, (name, group, quantity) in zip(of, outputs):
        if group == "total":
            x = totals[quantity]
        elif group == "coaxial":
            x = coaxial[quantity]
        elif group.startswith("wingtip"):
            x = wingtip[group][quantity]
        else:
            x = duals[name][quantity if group == "rotor" else "hub." + quantity]
        d[key] = {inp.key: _value(x.grad[col], inp) for inp, col in zip(inputs, columns)}  # type: ignore[union-attr]
    return {"result": result, "d": d}


def _changes(a: dict, b: dict) -> dict:
    """report/wingtip.py wingtip_result's `change` block of Duals: with the vortex (a) less without (b)."""
    change = {}
    for k in ("thrust_N", "power_W", "torque_Nm", "CT", "CP"):
        change[k] = a[k] - b[k]
        change[k.split("_")[0] + "_percent"] = 100.0 * (a[k] - b[k]) / abs(b[k])
    if a["eta"] is not None and b["eta"] is not None:
        change["eta"] = a["eta"] - b["eta"]
        change["delta_eta_percent"] = 100.0 * (a["eta"] - b["eta"]) / a["eta"]
    return change


def _names(x, what: str) -> list:
    if isinstance(x, str):
        x = [x]
    try:
        names = list(x)
    except TypeError:
        raise CaseError(what, f"must be a list of paths (got {x!r})") from None
    if not names:
        raise CaseError(what, "give at least one path")
    if len(set(map(str, names))) < len(names):
        raise CaseError(what, f"a path is given twice (got {names!r})")
    return names


def _columns(inputs: list[Input]) -> list[slice]:
    out, start = [], 0
    for inp in inputs:
        out.append(slice(start, start + inp.size))
        start += inp.size
    return out


def _value(g: np.ndarray, inp: Input):
    return [float(v) for v in g] if inp.size > 1 or (inp.station is None and inp.kind in ("twist_deg", "chord_R",
                                                                                          "chord_m")) else float(g[0])


def rotor_duals(s: RotorSolution, state: FlightState, inputs: list[Input], columns: list[slice], n: int,
                table: dict, trim_column: int | None, trim_by: str | None) -> dict[str, Dual]:
    """Every differentiable output of one solved rotor (design/paths.py ROTOR_OUTPUTS, HUB_OUTPUTS)
    as a Dual over the n inputs: its loads' derivatives (core/sensitivity.py) mapped to the inputs,
    and the result's formulas (core/metrics.py) evaluated on them. trim_column: the column of the
    rotor's trim variable (its rpm [1/min] or collective [deg], as trim_by says), or None."""
    rotor = s.rotor
    if rotor.inflow_gradient != "none" and s.skew_angle:  # the fixed point in the skew angle too
        return skewed_rotor_duals(s, state, inputs, columns, n, table, trim_column, trim_by)
    sens = rotor_sensitivity(s)
    R = rotor.radius
    mine = [(inp, col) for inp, col in zip(inputs, columns) if inp.rotor in (None, rotor.name)]
    g_loads = np.zeros((6, n))
    g_omega, g_coll, g_v0 = np.zeros(n), np.zeros(n), np.zeros((3, n))
    weights = None
    for inp, col in mine:
        k = inp.kind
        if k == "rpm":
            g_loads[:, col] = sens.omega[:, None] * RPM
            g_omega[col] = RPM
        elif k == "collective_deg":
            g_loads[:, col] = sens.collective[:, None] * DEG
            g_coll[col] = DEG
        elif k in ("twist_deg", "chord_R", "chord_m"):
            weights = station_weights(table, R, s.blade.r) if weights is None else weights
            w = weights
            if inp.station is not None:
                w = w[:, inp.station:inp.station + 1]
            scale = DEG if k == "twist_deg" else (R if k == "chord_R" else 1.0)
            g_loads[:, col] = ((sens.twist if k == "twist_deg" else sens.chord) @ w) * scale
            if k != "twist_deg":  # Viterna's CDmax follows the aspect ratio
                g_loads[:, col] += np.outer(sens.cd_max, cd_max_chord_slope(table, rotor.blade) @ w) * scale
        elif k in ("velocity_m_s", "inflow_angle_deg"):
            direction = velocity_tangent(state, k)
            g_loads[:, col] = (sens.freestream @ direction)[:, None]
            g_v0[:, col] = direction[:, None]
    if trim_column is not None:
        by_rpm = trim_by == "rpm"
        g_loads[:, trim_column] = (sens.omega * RPM) if by_rpm else (sens.collective * DEG)
        (g_omega if by_rpm else g_coll)[trim_column] = RPM if by_rpm else DEG
    return output_duals(s, g_loads, g_omega, g_coll, g_v0)


def _eliminate_trims(duals: dict[str, dict[str, Dual]], trims, inputs: list[Input], columns: list[slice],
                     n_user: int) -> None:
    """Each trimmed rotor's outputs with its trim's response (module docstring), in place: the trim
    residual g = q - q_req of each trimmed rotor gives dx/du = -g_u / g_x (the trims of separate
    rotors are independent, so the system is diagonal), and every output's gradient over the
    inputs becomes dO/du + dO/dx dx/du (the trim columns are then dropped)."""
    for j, (name, target) in enumerate(trims):
        g = duals[name][target.quantity].grad.copy()
        for inp, col in zip(inputs, columns):
            if inp.rotor == name and inp.kind == "trim":
                g[col] -= 1.0  # d(q - q_req)/d q_req
        x = n_user + j
        if g[x] == 0.0:
            raise CaseError(f"rotor.{name}.trim", "the trimmed quantity does not change with the trim variable "
                            "here, so the trim has no derivative")
        dx = -g[:n_user] / g[x]
        for out in duals[name].values():
            if not isinstance(out, Dual):  # an output not defined in this state (eta in hover: None)
                continue
            out.grad[:n_user] += out.grad[x] * dx
            out.grad[x] = 0.0
