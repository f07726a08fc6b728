"""Quasi-Newton steps for the wake geometry's fixed point p = f(p): Broyden's method over a few
parameters, starting from the plain iteration (Jacobian of G = f(p) - p is -I),

    J <- J + (dG - J dp) dp^T / (dp . dp),   p <- p - J^-1 G,

and Anderson's acceleration over many (the rotors' thrusts, convection ratios and circulations,
which together fix the prescribed wake: rotor.py, coupling.py).
"""
from __future__ import annotations

import numpy as np


class Broyden:
    """One Broyden step per call of step(p, f(p)); each step is limited to `limit` times
    max(|p|, scale) (scale: the parameters' size where they may pass through zero)."""

    def __init__(self, size: int, limit: float = 0.5, scale=0.0):
        self.scale = np.broadcast_to(np.asarray(scale, dtype=float), (size,))
        self.jac = -np.eye(size)
        self.last: tuple[np.ndarray, np.ndarray] | None = None
        self.limit = limit

    def step(self, p, fp) -> np.ndarray:
        p, G = np.asarray(p, dtype=float), np.asarray(fp, dtype=float) - np.asarray(p, dtype=float)
        if self.last is not None:
            dp, dG = p - self.last[0], G - self.last[1]
            if np.dot(dp, dp) > 0.0:
                self.jac = self.jac + np.outer(dG - self.jac @ dp, dp) / np.dot(dp, dp)
        self.last = (p, G)
        try:
            dp = -np.linalg.solve(self.jac, G)
        except np.linalg.LinAlgError:
            dp = G
        cap = self.limit * np.maximum(np.maximum(np.abs(p), self.scale), 1e-300)
        return p + np.clip(dp, -cap, cap)


class Anderson:
    """Anderson's (1965) acceleration of a fixed point x = f(x) over many unknowns (Walker & Ni 2011,
    type II, memory m): with the residuals g_k = f(x_k) - x_k of the last m passes, in units of `scale`,

        c = argmin |g_k - dG c|,   x_k+1 = x_k + g_k - (dX + dG) c,

    dX, dG the columns x_i+1 - x_i, g_i+1 - g_i. The first step is the plain iteration x_1 = f(x_0);
    each step is limited to `limit` times max(|x|, scale), componentwise.
    """

    def __init__(self, scale, memory: int = 6, limit: float = 0.5):
        self.scale = np.maximum(np.asarray(scale, dtype=float), 1e-300)
        self.memory = memory
        self.limit = limit
        self.xs: list[np.ndarray] = []
        self.gs: list[np.ndarray] = []

    def step(self, p, fp) -> np.ndarray:
        x = np.asarray(p, dtype=float) / self.scale
        g = np.asarray(fp, dtype=float) / self.scale - x
        self.xs.append(x)
        self.gs.append(g)
        del self.xs[:-self.memory - 1], self.gs[:-self.memory - 1]
        new = x + g
        if len(self.xs) > 1:
            dX = np.diff(np.array(self.xs), axis=0).T
            dG = np.diff(np.array(self.gs), axis=0).T
            c = np.linalg.lstsq(dG, g, rcond=1e-10)[0]
            new = x + g - (dX + dG) @ c
        cap = self.limit * np.maximum(np.abs(x), 1.0)
        return self.scale * (x + np.clip(new - x, -cap, cap))
