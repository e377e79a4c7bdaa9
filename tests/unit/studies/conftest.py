"""Fixtures of the design-study tests (issue 15): a short reference test, kept fast."""

import pytest

from fvthermal.damper.config import load_config


@pytest.fixture(scope="session")
def short_cfg():
    """The reference damper with a 300 s test saved every 30 s (the periodic solver: ~0.1 s a run)."""
    return load_config().with_overrides(**{"test.duration_s": 300.0, "solver.output_interval_s": 30.0})
