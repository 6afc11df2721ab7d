"""Classical fourth-order Runge-Kutta, sampled at given times: the circuits' integrator."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from .._types import FloatArray

__all__ = ["rk4_samples"]


def rk4_samples(
    deriv: Callable[[FloatArray], FloatArray], state: FloatArray, times: FloatArray, *, step: float
) -> FloatArray:
    """Integrate s' = deriv(s) from t = 0 with fixed steps (shortened to land on each time)
    and return the state at every time of ``times`` (any order, all ≥ 0), stacked."""
    if np.any(times < 0) or not np.all(np.isfinite(times)):
        raise ValueError("t: the circuit runs forward from t = 0; give finite t ≥ 0")
    out = np.empty((len(times), *np.shape(state)))
    now = 0.0
    for k in np.argsort(times, kind="stable"):
        target = float(times[k])
        while now < target:
            h = min(step, target - now)
            k1 = deriv(state)
            k2 = deriv(state + 0.5 * h * k1)
            k3 = deriv(state + 0.5 * h * k2)
            k4 = deriv(state + h * k3)
            state = state + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
            now += h
        out[k] = state
    return out
