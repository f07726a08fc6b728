"""The Harrington rotor 1 pair edgewise (docs/vortex-wake.md, "The coaxial pair in oblique flight"):
torque-balanced at CT = 0.004 (src/coaxprop/data/harrington_rotor1_coaxial.toml, as
validation/skewed_wake.py's last table), mu 0 and 0.05-0.25, the vortex wake's pair in both skewed
wakes against the momentum model's skewed coupling: shaft power over hover, the upper thrust share,
the upper wake's offset on the lower disk over R (the vortex wake: where its tip vortex crosses the
lower plane; the momentum model: z_ul tan chi), and the wall time of each point.

    python validation/vortex_pair_oblique.py    # writes validation/out/vortex_pair_oblique.csv

BLAS on one thread, as validation/vortex_robust.py (the lifting-line systems of the pair are
2 Nb P n = 960 unknowns at the defaults).
"""
from __future__ import annotations

import os

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import copy  # noqa: E402
import csv  # noqa: E402
import math  # noqa: E402
import time  # noqa: E402
import tomllib  # noqa: E402

from _common import ROOT, out_path  # noqa: E402

import coaxprop  # noqa: E402

MU = (0.0, 0.05, 0.1, 0.15, 0.2, 0.25)


def main() -> None:
    data = tomllib.loads((ROOT / "src" / "coaxprop" / "data" / "harrington_rotor1_coaxial.toml").read_text())
    R = data["rotor"][0]["radius_m"]
    tip = data["rotor"][0]["rpm"] * math.pi / 30.0 * R
    rows, hover = [], {}
    for model in ("momentum", "vortex_wake"):
        for mu in MU:
            d = copy.deepcopy(data)
            d["flight"] = {"velocity_m_s": mu * tip, "inflow_angle_deg": 90.0 if mu > 0 else 0.0}
            d["coaxial"]["interference"] = model
            t = time.perf_counter()
            try:
                res = coaxprop.solve_case(d)
            except coaxprop.errors.ConvergenceError as e:
                print(f"model {model} mu {mu}: not converged ({e}) {time.perf_counter() - t:.1f} s", flush=True)
                continue
            up, low, c = res["rotors"]["upper"], res["rotors"]["lower"], res["coaxial"]
            power = up["power_W"] + low["power_W"]
            hover.setdefault(model, power)
            rows.append({"model": model, "mu": mu, "CP": c["CP"], "power_over_hover": power / hover[model],
                         "upper_share": up["thrust_N"] / (up["thrust_N"] + low["thrust_N"]),
                         "offset_R": math.hypot(*c["wake_offset_m"]) / R, "seconds": time.perf_counter() - t})
            print(" ".join(f"{k} {v:.4g}" if isinstance(v, float) else f"{k} {v}" for k, v in rows[-1].items()),
                  flush=True)
    with open(out_path("vortex_pair_oblique.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)


if __name__ == "__main__":
    main()
