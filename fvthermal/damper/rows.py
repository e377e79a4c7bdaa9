"""The overlap rows of a compiled layout: each area or sliding conductance is a multiplier times the overlap of two
intervals that move affinely with the extension x (docs/model.md §3)."""

from __future__ import annotations

import numpy as np

__all__ = ["Rows"]

_WIDTH = 11


class Rows:
    """Overlap rows ``(s_lo, s_hi, s1, a0, a1, b0, b1, multiplier, shift_lo, shift_hi, shift_s)``, frozen to arrays;
    a shift multiplies the expanding oil's free-surface excursion delta: for a zone bound that is the free surface, or
    for a segment of the part it pushes (a floating piston).

    Rows are kept in blocks (one per :meth:`add_block`, one row per :meth:`add`), so that a rule over 10^5 segments
    adds its rows in one call."""

    def __init__(self):
        self._blocks = []
        self.n = 0

    def add(self, *row) -> int:
        """One row; returns its index."""
        return self.add_block(*row).start

    def add_block(self, *columns) -> range:
        """Rows whose columns are numbers or equally long 1-D arrays (broadcast); returns their indices."""
        if len(columns) != _WIDTH:
            raise ValueError(f"an overlap row has {_WIDTH} columns, got {len(columns)}")
        cols = np.broadcast_arrays(*(np.asarray(c, dtype=float) for c in columns))
        block = np.stack([np.atleast_1d(c) for c in cols], axis=1)
        self._blocks.append(block)
        start, self.n = self.n, self.n + len(block)
        return range(start, self.n)

    def arrays(self, order):
        """The 11 columns of the rows ``order`` (indices from :meth:`add` / :meth:`add_block`), each a 1-D array."""
        allrows = np.concatenate(self._blocks, axis=0) if self._blocks else np.zeros((0, _WIDTH))
        a = allrows[np.asarray(order, dtype=np.int64).reshape(-1)] if len(order) else np.zeros((0, _WIDTH))
        return [a[:, k].copy() for k in range(_WIDTH)]
