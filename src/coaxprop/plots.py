"""Figures (matplotlib, imported here only, drawn off-screen)."""
from __future__ import annotations


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def spanwise_loads(result: dict, path: str, title: str = "") -> str:
    """dCT/dr and dCQ/dr over r/R for every rotor of a result, to a PNG."""
    plt = _pyplot()
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4), constrained_layout=True)
    for name, rot in result["rotors"].items():
        s = rot["sections"]
        a.plot(s["r_R"], s["dCT_dr"], marker=".", label=name)
        b.plot(s["r_R"], s["dCQ_dr"], marker=".", label=name)
    a.set(xlabel="r/R", ylabel="dCT/dr", title="thrust")
    b.set(xlabel="r/R", ylabel="dCQ/dr", title="torque")
    for ax in (a, b):
        ax.grid(alpha=0.3)
        ax.legend()
    if title:
        fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def ct_cp_polar(model_ct, model_cp, measured_ct, measured_cp, path: str, title: str = "") -> str:
    """CT against CP, model line and measured points, to a PNG."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(5.5, 4.5), constrained_layout=True)
    ax.plot(model_cp, model_ct, "-", label="coaxprop BEMT")
    ax.plot(measured_cp, measured_ct, "o", mfc="none", label="measured (Harrington 1951)")
    ax.set(xlabel="CP", ylabel="CT", title=title)
    ax.grid(alpha=0.3)
    ax.legend()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path
