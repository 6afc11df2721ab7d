"""The array types every module names (after manim's named array types): one place, so
that a (n, 2) float array is a ``FloatArray`` everywhere."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

__all__ = ["BoolArray", "CodeArray", "ComplexArray", "FloatArray", "IntArray"]

FloatArray = NDArray[np.float64]  # coordinates, parameters, weights
ComplexArray = NDArray[np.complex128]  # points as x + iy
IntArray = NDArray[np.int64]  # indices
BoolArray = NDArray[np.bool_]  # masks
CodeArray = NDArray[np.int8]  # point kinds (0 start, 1 smooth, 2 corner, 3 end)
