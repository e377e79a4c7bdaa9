"""The default content of a result folder: what people read always, the full history when small or asked for.

A result over the threshold (here lowered so that the small reference run crosses it) has the probes, the
temperatures at the output times, the final state and the ledger, and no ``history.csv`` nor path heat rates; its
``COMPLETE`` and ``summary.json`` say so; ``full_history=True`` writes them anyway; it loads back, and the
temperatures it keeps are bit-exact.
"""

import json

import numpy as np

from fvthermal import results as R
from fvthermal.results import damper_profiles, load_result, write_result


def _args(run):
    m = run.model
    return dict(solution=run.solution, summary=run.summary(), config_resolved=m.config.resolved(),
                probes=dict(run.probe_history_K), profiles=damper_profiles(m))


def test_small_history_written_by_default(damper_run, tmp_path):
    out = write_result(tmp_path / "small", **_args(damper_run))
    assert (out / "history.csv").is_file()
    assert json.loads((out / "COMPLETE").read_text())["history"] == "written"
    assert "history" not in json.loads((out / "summary.json").read_text())


def test_large_history_omitted_unless_asked(damper_run, tmp_path, monkeypatch):
    sol = damper_run.solution
    monkeypatch.setattr(R, "HISTORY_AUTO_VALUES", sol.T.size - 1)
    out = write_result(tmp_path / "large", **_args(damper_run))
    files = {p.name for p in out.iterdir()}
    assert "history.csv" not in files
    assert {"probes.csv", "profiles.json", "ledger.json", "summary.json", "solution.npz", "COMPLETE"} <= files
    marker = json.loads((out / "COMPLETE").read_text())
    assert marker["history"] == "omitted" and "history.csv" not in marker["files"]
    summary = json.loads((out / "summary.json").read_text())
    assert "--full-history" in summary["history"] and summary["final_K"] == json.loads(json.dumps(damper_run.summary()))["final_K"]
    got = load_result(out)
    assert got.solution.Q is None
    assert got.solution.T.tobytes() == sol.T.tobytes() and got.solution.M.tobytes() == sol.M.tobytes()
    for k, v in damper_run.probe_history_K.items():
        assert got.probes[k].tobytes() == np.asarray(v, float).tobytes()
    assert got.solution.ledger == sol.ledger
    full = write_result(tmp_path / "asked", **_args(damper_run), full_history=True)
    assert (full / "history.csv").is_file() and load_result(full).solution.Q is not None
