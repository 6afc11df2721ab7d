"""How alike two pictures are, for the film tests and the film benchmark (numpy and scipy
only: the benchmarks run where the test extras are not installed)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["ssim"]


def ssim(a: NDArray[np.uint8], b: NDArray[np.uint8]) -> float:
    """Mean SSIM of two (h, w, 3) pictures, channel by channel (Wang et al. 2004: a
    Gaussian window of sigma 1.5, K1 = 0.01, K2 = 0.03)."""
    from scipy.ndimage import gaussian_filter

    c1, c2 = (0.01 * 255) ** 2, (0.03 * 255) ** 2
    out = []
    for k in range(3):
        x, y = a[..., k].astype(np.float64), b[..., k].astype(np.float64)

        def blur(v: NDArray[np.float64]) -> NDArray[np.float64]:
            return np.asarray(gaussian_filter(v, 1.5, truncate=3.5))

        mx, my = blur(x), blur(y)
        vx, vy, cxy = blur(x * x) - mx * mx, blur(y * y) - my * my, blur(x * y) - mx * my
        s = ((2 * mx * my + c1) * (2 * cxy + c2)) / ((mx * mx + my * my + c1) * (vx + vy + c2))
        out.append(float(s.mean()))
    return float(np.mean(out))
