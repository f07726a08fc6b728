"""How a coaxial pair is coupled and trimmed (the case's [coaxial] choices), and its converged
solution."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from coaxprop.core.solver import RotorSolution
from coaxprop.coupling.coaxial.wake import Contraction

SLIPSTREAM = ("annulus_mean", "blade")


SWIRL = ("angular_momentum", "seed", "none")


LOWER_ON_UPPER = ("radial", "on_axis", "none")


TRIMS = ("none", "torque")


TRIM_BY = ("collective", "rpm")


ACCELERATION = ("broyden", "none")


WAKES = ("prescribed", "free")  # vortex wake: Landgrebe's geometry (coupling/vortex/wake.py) or relaxed (free_wake.py)


INTERFERENCE = ("momentum", "vortex_wake")  # momentum fields (this package) or vortex wakes (coupling/vortex)


KAPPA_INT = {"torque": 1.2657, "none": 1.2808}  # Leishman & Ananthan's interference factors


@dataclass(frozen=True)
class CoaxialOptions:
    """How the pair is coupled and trimmed (module docstring; docs/coaxial.md)."""

    spacing: float  # axial distance between the rotor planes [m]
    slipstream: str = "annulus_mean"
    swirl: str = "angular_momentum"
    lower_on_upper: str = "radial"
    r_c_R: float | None = None  # contracted wake radius over the upper radius, or None: Landgrebe
    trim: str = "none"  # "none" | "torque"
    trim_by: str = "collective"  # "collective" | "rpm"
    thrust: float | None = None  # required total thrust [N] (trims both rotors), or None
    thrust_key: str = "thrust_N"  # the case key the required thrust came from (for errors)
    tolerance: float = 1e-10
    max_iterations: int = 200
    relaxation: float = 1.0  # under-relaxation of U_lz0 (acceleration = "none" only)
    acceleration: str = "broyden"  # "broyden" | "none"
    coupling: bool = True  # False: no field from either rotor acts on the other
    interference: str = "momentum"  # "momentum" | "vortex_wake" (coupling/vortex, docs/vortex-wake.md)
    index_angle: float | None = None  # co-rotating vortex wake: azimuth of the lower blades behind the upper's [rad]
    wake_turns: float = 4.0  # vortex wake: revolutions of helix before the far-wake cylinder
    wake_segments_per_turn: int = 36  # vortex wake: straight segments per revolution
    core_radius_c: float = 0.1  # vortex wake: core radius at release over the tip chord
    wake_phases: int = 8  # vortex wake: relative phases averaged where the pair's phase sweeps
    vortex_panels: int = 30  # vortex wake: lifting-line panels per blade
    wake: str = "prescribed"  # vortex wake: "prescribed" | "free" (tip vortices relaxed, vortex/free_wake.py)


@dataclass(frozen=True)
class CoaxialSolution:
    """A converged coaxial pair: both rotor solutions, the coupling state, the history."""

    upper: RotorSolution
    lower: RotorSolution
    options: CoaxialOptions
    contraction: Contraction
    wake_offset: np.ndarray  # in-plane offset of the contracted wake at the lower plane [m]
    lower_mean_induced: float  # U_lz0 [m/s]
    iterations: int
    history: dict
