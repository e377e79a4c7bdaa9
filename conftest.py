"""pytest at the repository root: the modules that need an optional extra are not collected without it."""

try:
    import pythonfmu  # noqa: F401  (the fmu extra)
except ImportError:
    collect_ignore = ["fvthermal/fmu_slave.py"]
