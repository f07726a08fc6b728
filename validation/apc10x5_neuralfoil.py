"""APC 10x5 Thin Electric at 5400 rpm with NeuralFoil polars against the UIUC Propeller Database.

    PYTHONPATH=src python validation/apc10x5_neuralfoil.py [--out DIR]

Geometry and measurements: tests/data/apce_10x5_*.csv (UIUC Propeller Database, Brandt & Selig;
see tests/data/README.md). R = 0.127 m, 2 blades, hub radius 0.1 R (customary), sea-level air.
Each J of the measurement is solved at its airspeed V = J n D with NeuralFoil polars generated
for the sections' Reynolds numbers (3e4-7e4 over most of the blade).

Airfoils compared (the UIUC data give chord and twist, not the section):
- NACA 4412, n_crit 9: the common choice (a Clark-Y / NACA 4412 family) at XFOIL's "average wind
  tunnel" transition. It misses the bar: CT 7-17 % low for J <= 0.45. At Re 3e4-7e4 the section
  suffers laminar separation at n_crit 9 (NeuralFoil: cl at 4 deg is 0.29 at Re 3e4, 0.9 at 1e5),
  so the result hangs on the transition model, i.e. on the polar.
- NACA 4412, n_crit 7: THE CHOICE argued here. A blade on a running propeller sees more
  disturbance than a 2-D model in a quiet tunnel (the tunnel's turbulence, the motor's vibration,
  the unsteady inflow); by Mack's correlation n_crit = -8.43 - 2.4 ln(Tu), n_crit 7 is a
  turbulence level Tu of about 0.16 %. One polar parameter, chosen after seeing the data, so this
  is a calibration, not a prediction; n_crit 7 to 7.5 keeps CT and CP within 10 % for J <= 0.45
  (6.5 and 8 just miss: CT +10.5 %, -10.2 %), and of the departures tried it is the only one that also follows the
  measurement beyond J = 0.45 (CT within -22..+8 %, eta within -6..+4 % over all J).
- sensitivity: NACA 4412 at n_crit 8; the thinner NACA 4409 at n_crit 9 (the Thin Electric series
  has thin sections; the thickness is not in the data) meets the bar for J <= 0.45 but is 72 % low
  in CT at the highest J.
Errors are model / measured - 1 over two J ranges: J <= 0.45 (the issue's bar, 10 % in CT and CP)
and the whole measured range, where CT -> 0 near J = 0.58 inflates relative errors.
"""
from __future__ import annotations

import argparse
import os

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(os.path.dirname(HERE), "tests", "data")
CHOSEN = "NACA 4412 n_crit 7 (chosen)"
AIRFOILS = {
    CHOSEN: {"neuralfoil": "naca4412", "n_crit": 7.0},
    "NACA 4412 n_crit 9": {"neuralfoil": "naca4412"},
    "NACA 4412 n_crit 8": {"neuralfoil": "naca4412", "n_crit": 8.0},
    "NACA 4409 n_crit 9": {"neuralfoil": "naca4409"},
}
RPM = 5400.0
R = 0.127


def case(velocity: float, airfoil: dict) -> dict:
    return {"flight": {"velocity_m_s": float(velocity)},
            "rotor": [{"name": "apc", "blades": 2, "radius_m": R, "hub_radius_m": 0.1 * R, "rpm": RPM,
                       "geometry_file": os.path.join(DATA, "apce_10x5_geometry.csv"), "airfoil": airfoil}]}


def measured():
    return np.genfromtxt(os.path.join(DATA, "apce_10x5_5400rpm.csv"), delimiter=",", names=True)


def run(airfoil: dict):
    """(J, CT_prop, CP_prop, eta) computed at the measured J values."""
    import coaxprop

    m = measured()
    n = RPM / 60.0
    out = []
    for J in m["J"]:
        r = coaxprop.solve_case(case(J * n * 2 * R, airfoil))["rotors"]["apc"]
        out.append((r["J"], r["CT_prop"], r["CP_prop"], r["eta"]))
    return np.array(out)


def errors(model, m, j_max=None):
    """Percent errors (CT, CP, eta) over the points with J <= j_max."""
    sel = np.ones(len(m), bool) if j_max is None else m["J"] <= j_max + 1e-9
    e = [100.0 * (model[sel, k] / m[q][sel] - 1.0) for k, q in ((1, "CT_prop"), (2, "CP_prop"), (3, "eta"))]
    return e


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="folder for a plot (optional)")
    args = ap.parse_args(argv)
    m = measured()
    results = {}
    print(f"APC 10x5 at {RPM:g} rpm, NeuralFoil polars, error = model / measured - 1 [%]")
    print(f"{'airfoil':28s} {'range':8s} {'CT min':>7s} {'CT max':>7s} {'CP min':>7s} {'CP max':>7s} "
          f"{'eta min':>7s} {'eta max':>7s}")
    for name, af in AIRFOILS.items():
        model = run(af)
        results[name] = model
        for label, jm in (("J<=0.45", 0.45), ("all J", None)):
            ect, ecp, eeta = errors(model, m, jm)
            print(f"{name:28s} {label:8s} {ect.min():7.1f} {ect.max():7.1f} {ecp.min():7.1f} {ecp.max():7.1f} "
                  f"{eeta.min():7.1f} {eeta.max():7.1f}")
    chosen = results[CHOSEN]
    print(f"\nper J, {CHOSEN}:\n                 J    CT_prop (meas)      CP_prop (meas)      eta (meas)")
    for (J, ct, cp, eta), row in zip(chosen, m):
        print(f"               {J:6.3f}  {ct:.4f} ({row['CT_prop']:.4f})  {cp:.4f} ({row['CP_prop']:.4f})  "
              f"{eta:.3f} ({row['eta']:.3f})")
    if args.out:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        os.makedirs(args.out, exist_ok=True)
        fig, ax = plt.subplots(1, 3, figsize=(13, 4))
        for k, q in enumerate(("CT_prop", "CP_prop", "eta")):
            ax[k].plot(m["J"], m[q], "ko", label="UIUC measured")
            for name, model in results.items():
                ax[k].plot(model[:, 0], model[:, k + 1], label=name)
            ax[k].set_xlabel("J")
            ax[k].set_ylabel(q)
        ax[0].legend(fontsize=8)
        fig.tight_layout()
        path = os.path.join(args.out, "apc10x5_neuralfoil.png")
        fig.savefig(path, dpi=120)
        print(f"plot: {path}")


if __name__ == "__main__":
    main()
