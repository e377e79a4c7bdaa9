"""The CSV writer's text: every number as repr(float) (shortest round trip), rows in order, the header first."""

import csv
import io

import numpy as np

from fvthermal.results import _write_csv


def test_csv_numbers_are_the_shortest_round_trip_text_of_each_value(tmp_path):
    rng = np.random.default_rng(1)
    cols = [rng.normal(300.0, 30.0, 40), np.arange(40), rng.random(40) * 1e-300,
            np.array([np.inf, -np.inf] + [1.0 / 3.0] * 38)]
    _write_csv(tmp_path / "a.csv", ["t", "a", "b", "c"], cols)
    ref = io.StringIO()
    w = csv.writer(ref, lineterminator="\n")
    w.writerow(["t", "a", "b", "c"])
    for row in zip(*cols):
        w.writerow([repr(float(v)) for v in row])
    text = (tmp_path / "a.csv").read_text()
    assert text == ref.getvalue()
    back = np.array([[float(v) for v in r] for r in list(csv.reader(io.StringIO(text)))[1:]])
    np.testing.assert_array_equal(back, np.column_stack(cols))  # exact round trip
