"""A rotor's own induction model in a case file: blade element momentum theory (the default) or
the rotor alone in its prescribed vortex wake (coupling/vortex/, docs/vortex-wake.md), with the
wake's numerics; and the refusals of a vortex-wake rotor where another model owns its inflow.

The numerics keys are those of a coaxial pair's vortex wake ([coaxial], docs/interface.md), with
the same ranges; `wake_phases` of a rotor alone is the number of blade positions per blade passage
at which the circulation is solved in oblique flow (the wake is steady in the rotating frame in
axial flow, where it is not used).
"""
from __future__ import annotations

from dataclasses import dataclass

from coaxprop.case.tables import Table
from coaxprop.coupling.coaxial.options import WAKES
from coaxprop.errors import CaseError

INDUCTIONS = ("momentum", "vortex_wake")
ROTOR_VORTEX_KEYS = ("wake_turns", "wake_segments_per_turn", "core_radius_c", "wake_phases", "vortex_panels", "wake")


@dataclass(frozen=True)
class VortexInduction:
    """The numerics of a rotor solved alone in its prescribed vortex wake: helix turns before the
    far-wake cylinders, straight segments per turn, the core radius at release over the tip chord,
    blade positions per blade passage in oblique flow, lifting-line panels per blade, and the wake:
    "prescribed" or "free" (the tip vortex relaxed, hover and axial climb; coupling/vortex/free_rotor.py)."""

    wake_turns: float = 4.0
    wake_segments_per_turn: int = 36
    core_radius_c: float = 0.1
    wake_phases: int = 6
    vortex_panels: int = 30
    wake: str = "prescribed"


def wake_numerics(t: Table, phases: int) -> dict:
    """The vortex wake's numerics keys of table t (rotor or [coaxial]) with their ranges; `phases`
    the default of wake_phases."""
    return {"wake_turns": t.number("wake_turns", 4.0, ge=0.5, le=50.0),
            "wake_segments_per_turn": t.integer("wake_segments_per_turn", 36, ge=8, le=360),
            "core_radius_c": t.number("core_radius_c", 0.1, gt=0.0, le=1.0),
            "wake_phases": t.integer("wake_phases", phases, ge=1, le=64),
            "vortex_panels": t.integer("vortex_panels", 30, ge=4, le=200)}


def refuse_vortex_keys(t: Table, keys: tuple, chooser: str) -> None:
    """With `chooser` ("induction" of a rotor, "interference" of [coaxial]) at "momentum", the first
    vortex-wake key of t given is refused, naming it."""
    for k in keys:
        if t.has(k):
            raise CaseError(t.key(k), f"applies only with {chooser} = \"vortex_wake\" (got it with "
                            f"{chooser} = \"momentum\")")


def parse_induction(t: Table) -> VortexInduction | None:
    """The rotor's `induction` ("momentum", the default: None; "vortex_wake": its numerics). With
    momentum theory the vortex keys are refused, naming the first one given."""
    induction = t.string("induction", "momentum", choices=INDUCTIONS)
    if induction == "momentum":
        refuse_vortex_keys(t, ROTOR_VORTEX_KEYS, "induction")
        return None
    return VortexInduction(**wake_numerics(t, VortexInduction.wake_phases),
                           wake=t.string("wake", "prescribed", choices=WAKES))


def refuse_vortex_rotor(name: str, rotor, case_coaxial, wing, trims: dict) -> None:
    """A rotor with induction = "vortex_wake" is solved alone in its own wake: refused (naming
    rotor.NAME.induction) in a coaxial pair (whose [coaxial] interference chooses the model), as the
    wingtip propeller (the tip vortex is a momentum-model inflow field), with its own trim, with a
    skewed-wake inflow gradient (the vortex wake makes its own) and with swept blades."""
    key = f"rotor.{name}.induction"
    if case_coaxial is not None and name in (case_coaxial.upper, case_coaxial.lower):
        raise CaseError(key, "a rotor of a coaxial pair takes the pair's model: give coaxial.interference = "
                        "\"vortex_wake\" instead (got induction = \"vortex_wake\" on the rotor)")
    if wing is not None and name == getattr(wing, "propeller", None):
        raise CaseError(key, "the wingtip propeller is solved in the tip vortex by momentum theory; the vortex "
                        "wake is not coupled to a wing (got induction = \"vortex_wake\")")
    if name in trims:
        raise CaseError(key, "a rotor in its vortex wake is not trimmed by rotor.NAME.trim; give its rpm and "
                        "collective (got a trim with induction = \"vortex_wake\")")
    if rotor.inflow_gradient != "none":
        raise CaseError(f"rotor.{name}.inflow_gradient", "the vortex wake makes its own fore-aft inflow "
                        f"gradient: leave inflow_gradient out with induction = \"vortex_wake\" "
                        f"(got {rotor.inflow_gradient!r})")
    if rotor.blade.sweep is not None:
        raise CaseError(key, "the lifting line of the vortex wake has no swept sections (got sweep_deg "
                        "with induction = \"vortex_wake\")")
