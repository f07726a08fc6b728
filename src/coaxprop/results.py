"""Solutions to the JSON structure of CONTRACT.md, and the summary table printed by the CLI."""
from __future__ import annotations

import math

import numpy as np

from .metrics import (figure_of_merit, propeller_coefficients, propulsive_efficiency,
                      rotorcraft_coefficients)
from .solver import RotorSolution


def _f(x):
    """A JSON number, or None for a quantity that is not defined."""
    return None if x is None else float(x)


def rotor_result(s: RotorSolution) -> dict:
    """The CONTRACT.md rotor entry (with extensions: hub loads, per-azimuth distributions)."""
    rotor, env = s.rotor, s.environment
    R, omega, rho = rotor.radius, rotor.omega, env.density
    CT, CQ, CP = rotorcraft_coefficients(s.thrust, s.torque, s.power, rho, R, omega)
    speed = float(np.linalg.norm(s.freestream))
    axial = float(s.freestream[2])
    CT_prop, CP_prop, J = propeller_coefficients(s.thrust, s.power, speed, rho, R, omega)
    hover = speed == 0.0
    el = s.elements
    x = s.blade.r / R
    q = rho * math.pi * R**2 * (omega * R) ** 2
    dT, dQ = s.dT_dr, s.dQ_dr
    return {
        "thrust_N": s.thrust, "torque_Nm": s.torque, "power_W": s.power,
        "CT": CT, "CQ": CQ, "CP": CP,
        "CT_prop": CT_prop, "CP_prop": CP_prop, "J": J,
        "eta": _f(propulsive_efficiency(s.thrust, s.power, axial)),
        "FM": _f(figure_of_merit(CT, CP)) if hover else None,
        "collective_deg": math.degrees(rotor.collective), "rpm": rotor.rpm,
        "rotation": rotor.rotation, "radius_m": R, "blades": rotor.blade.blades,
        "azimuths": int(s.psi.size),
        "airspeed_m_s": speed, "axial_speed_m_s": axial,
        "hub": {"H_N": float(s.hub_force[0]), "Y_N": float(s.hub_force[1]),
                "Mx_Nm": float(s.hub_moment[0]), "My_Nm": float(s.hub_moment[1]),
                "frame": "rotor axes: x_r in-plane (psi = 0), y_r = z_r x x_r, z_r downstream"},
        "turbulent_wake_fraction": s.turbulent_wake_fraction,
        "sections": {
            "r_R": x.tolist(),
            "dCT_dr": (dT * R / q).tolist(), "dCQ_dr": (dQ / q).tolist(),
            "dT_dr_N_m": dT.tolist(), "dQ_dr_Nm_m": dQ.tolist(),
            "chord_m": s.blade.chord.tolist(),
            "pitch_deg": np.degrees(s.blade.twist + rotor.collective).tolist(),
            "alpha_deg": np.degrees(el.alpha.mean(axis=0)).tolist(),
            "phi_deg": np.degrees(el.phi.mean(axis=0)).tolist(),
            "cl": el.cl.mean(axis=0).tolist(), "cd": el.cd.mean(axis=0).tolist(),
            "F": el.F.mean(axis=0).tolist(),
            "induced_axial_m_s": (el.w * np.cos(el.phi)).mean(axis=0).tolist(),
            "induced_swirl_m_s": (el.w * np.sin(el.phi)).mean(axis=0).tolist(),
            "reynolds": el.reynolds.mean(axis=0).tolist(), "mach": el.mach.mean(axis=0).tolist(),
        },
        "azimuthal": {
            "psi_deg": np.degrees(s.psi).tolist(),
            "dT_dr_N_m": el.dT.tolist(), "dQ_dr_Nm_m": el.dQ.tolist(),
            "alpha_deg": np.degrees(el.alpha).tolist(),
        },
    }


def signed_torque(s: RotorSolution) -> float:
    """The shaft torque with the CONTRACT.md sign: positive for a counter-clockwise rotor."""
    return s.torque if s.rotor.rotation == "ccw" else -s.torque


def case_result(solutions: list[RotorSolution], warnings: list[str]) -> dict:
    rotors = {s.rotor.name: rotor_result(s) for s in solutions}
    total = {"thrust_N": sum(s.thrust for s in solutions), "power_W": sum(s.power for s in solutions),
             "net_torque_Nm": sum(signed_torque(s) for s in solutions)}
    return {"converged": True, "rotors": rotors, "total": total, "warnings": warnings}


def summary_table(result: dict) -> str:
    """A readable table of the main results, one column per rotor."""
    names = list(result["rotors"])
    rows = [("thrust", "N", "thrust_N", "{:.6g}"), ("torque", "N m", "torque_Nm", "{:.6g}"),
            ("power", "W", "power_W", "{:.6g}"), ("rpm", "1/min", "rpm", "{:.6g}"),
            ("collective", "deg", "collective_deg", "{:.4g}"),
            ("CT", "rotorcraft", "CT", "{:.5e}"), ("CP", "rotorcraft", "CP", "{:.5e}"),
            ("CT_prop", "propeller", "CT_prop", "{:.5f}"), ("CP_prop", "propeller", "CP_prop", "{:.5f}"),
            ("J", "", "J", "{:.4f}"), ("eta", "", "eta", "{:.4f}"), ("FM", "", "FM", "{:.4f}"),
            ("azimuths", "", "azimuths", "{}")]
    width = max(12, *(len(n) for n in names))
    lines = [f"{'':<12}{'':<12}" + "".join(f"{n:>{width + 2}}" for n in names)]
    for label, unit, key, fmt in rows:
        cells = []
        for n in names:
            v = result["rotors"][n].get(key)
            cells.append(f"{'-' if v is None else fmt.format(v):>{width + 2}}")
        lines.append(f"{label:<12}{unit:<12}" + "".join(cells))
    t = result["total"]
    lines.append(f"total: thrust {t['thrust_N']:.6g} N, power {t['power_W']:.6g} W, "
                 f"net torque {t['net_torque_Nm']:.6g} N m (ccw positive)")
    if "wing" in result:  # a propeller behind a wing tip
        from .wingtip_result import summary_lines

        lines += summary_lines(result)
    for w in result.get("warnings", []):
        lines.append(f"warning: {w}")
    return "\n".join(lines)
