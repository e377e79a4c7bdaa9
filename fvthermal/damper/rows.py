"""The overlap rows of a compiled layout: each area or sliding conductance is a multiplier times the overlap of two
intervals that move affinely with the extension x (docs/model.md §3)."""

from __future__ import annotations

import numpy as np

__all__ = ["Rows"]


class Rows:
    """Overlap rows ``(s_lo, s_hi, s1, a0, a1, b0, b1, multiplier, shift_lo, shift_hi, shift_s)``, frozen to arrays;
    a shift multiplies the expanding oil's free-surface excursion delta: for a zone bound that is the free surface, or
    for a segment of the part it pushes (a floating piston)."""

    def __init__(self):
        self.data = []

    def add(self, *row):
        self.data.append(tuple(float(v) for v in row))
        return len(self.data) - 1

    def arrays(self, order):
        a = np.array([self.data[i] for i in order], dtype=float).reshape(-1, 11)
        return [a[:, k].copy() for k in range(11)]
