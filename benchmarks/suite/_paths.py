"""Where the benchmark suite lives: the working tree it benchmarks."""

from pathlib import Path

_HERE = Path(__file__).resolve().parents[1]  # benchmarks/
_ROOT = _HERE.parent
