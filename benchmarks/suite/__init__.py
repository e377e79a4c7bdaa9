"""The sections of the fvthermal benchmark suite (run by ``benchmarks/run.py``), one module each."""
