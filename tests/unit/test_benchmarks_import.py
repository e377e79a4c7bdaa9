"""CI smoke test of the benchmark suite: benchmarks/run.py imports and its smallest run writes the documented JSON.

Timings are not asserted (CI machines are noisy); only the structure of the document is.
"""

import json
import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_smoke_run_writes_the_documented_json(tmp_path, capsys, repo_script):
    bench = repo_script("benchmarks/run.py")
    out = tmp_path / "bench.json"
    doc = bench.main(["--smoke", "--json", "--out", str(out)])
    printed = json.loads(capsys.readouterr().out)
    saved = json.loads(out.read_text(encoding="utf-8"))
    assert saved == printed == json.loads(json.dumps(doc))

    for key in ("machine", "baseline", "reference", "scaling", "same_physics", "tridiagonal", "targets"):
        assert key in saved, key
    for key in ("platform", "cpu_count", "numpy", "scipy"):
        assert key in saved["machine"], key

    base = saved["baseline"]
    assert isinstance(base, list) and {r["solver"] for r in base} >= {"explicit", "periodic"}
    for row in base:
        for key in bench.BASELINE_KEYS:
            assert key in row, (row["solver"], key)
    explicit = next(r for r in base if r["solver"] == "explicit")
    assert explicit["speedup_vs_explicit"] == 1.0 and explicit["baseline"] is True
    periodic = next(r for r in base if r["solver"] == "periodic")
    assert periodic["max_dev_K"] >= 0 and periodic["steps"] > 0

    scaling = saved["scaling"]
    assert isinstance(scaling, list) and any(r["solver"] == "periodic" for r in scaling)
    for row in scaling:
        for key in bench.SCALING_KEYS:
            assert key in row, (row["solver"], key)
    assert "independent_check" in saved["reference"]


def test_table_renders_from_a_saved_document(tmp_path, capsys, repo_script):
    bench = repo_script("benchmarks/run.py")
    doc = {"mode": "smoke", "machine": {}, "baseline_info": {"volumes": 17, "duration_s": 30.0, "period_s": 15.0,
                                                            "compared_from_s": 15.0, "output_interval_s": 3.0},
           "baseline": [{"solver": "explicit", "wall_s": 1.0, "steps": 3000, "max_dev_K": 0.0, "max_dev_end_K": 0.0,
                         "speedup_vs_explicit": 1.0, "baseline": True},
                        {"solver": "solve_ivp BDF", "wall_s": None, "steps": None, "max_dev_K": None,
                         "speedup_vs_explicit": None, "skipped": "budget"}],
           "scaling": [{"n_rod": 10, "n_volumes": 24, "solver": "periodic", "wall_s": 0.1, "build_s": 0.01,
                        "ns_per_volume_step": 1e5, "steps": 10}],
           "targets": [{"target": "t", "value": 1.0, "limit": 2.0, "met": True}]}
    path = tmp_path / "saved.json"
    path.write_text(json.dumps(doc), encoding="utf-8")
    bench.main(["--from-json", str(path)])
    text = capsys.readouterr().out
    assert "explicit" in text and "SKIPPED" in text and "periodic" in text
