"""ParaView output: every cell carries its volume's temperature; the pvd indexes every file with its time."""

import json
import xml.etree.ElementTree as ET

import meshio
import numpy as np
import pytest

from fvthermal.damper.config import load_config
from fvthermal.damper.model import build_model
from fvthermal.damper.run import run_model
from fvthermal.results import ResultExistsError
from fvthermal.vtk import KINDS, merged_mesh, write_vtk_series


def read_pvd(path):
    root = ET.parse(path).getroot()
    assert root.tag == "VTKFile" and root.get("type") == "Collection"
    return [(float(d.get("timestep")), d.get("file")) for d in root.iter("DataSet")]


def test_series_carries_the_solution(damper_run, tmp_path):
    model, sol = damper_run.model, damper_run.solution
    out = write_vtk_series(model, sol, tmp_path / "vtk", sections=12)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["vtk"]  # no temporary folder left
    entries = read_pvd(out / "damper.pvd")
    assert [t for t, _ in entries] == sol.t.tolist()
    assert [f for _, f in entries] == [f"T_{k:04d}.vtu" for k in range(len(sol.t))]
    info = json.loads((out / "volumes.json").read_text())
    assert info["names"] == sol.names
    assert set(info["volume_id"]) == set(sol.names)  # solids and fluids
    for k, (_, fname) in enumerate(entries):
        m = meshio.read(out / fname)
        assert list(m.cells_dict) == ["triangle"]
        vid = m.cell_data["volume_id"][0]
        T = m.cell_data["T_K"][0]
        assert len(vid) == len(m.cells_dict["triangle"])
        np.testing.assert_array_equal(T, sol.T[k, vid])  # exactly its volume's temperature
        np.testing.assert_allclose(m.cell_data["T_C"][0], sol.T[k, vid] - 273.15, rtol=0, atol=1e-12)
        assert set(vid.tolist()) == set(range(len(sol.names)))
        kinds = m.cell_data["kind"][0]
        for name, code in (("rco", KINDS["liquid"]), ("air", KINDS["gas"]), ("r1", KINDS["solid"])):
            assert set(kinds[vid == sol.names.index(name)].tolist()) == {code}


def test_chosen_times_and_only_solids(damper_run, tmp_path):
    model, sol = damper_run.model, damper_run.solution
    out = write_vtk_series(model, sol, tmp_path / "vtk", times=[90.0, 600.0], sections=8, include_fluids=False)
    entries = read_pvd(out / "damper.pvd")
    assert entries == [(90.0, "T_0000.vtu"), (600.0, "T_0001.vtu")]
    m = meshio.read(out / "T_0000.vtu")
    vid = m.cell_data["volume_id"][0]
    np.testing.assert_array_equal(m.cell_data["T_K"][0], sol.at(90.0)[vid])
    assert not {"rco", "bco", "reco", "air"} & {sol.names[i] for i in set(vid.tolist())}
    m = meshio.read(out / "T_0001.vtu")
    np.testing.assert_array_equal(m.cell_data["T_K"][0], sol.T[-1, m.cell_data["volume_id"][0]])


def test_existing_folder_is_refused(damper_run, tmp_path):
    (tmp_path / "vtk").mkdir()
    (tmp_path / "vtk" / "mine.txt").write_text("keep")
    with pytest.raises(ResultExistsError, match="already exists"):
        write_vtk_series(damper_run.model, damper_run.solution, tmp_path / "vtk")
    assert [p.name for p in (tmp_path / "vtk").iterdir()] == ["mine.txt"]


def test_failed_write_leaves_nothing(damper_run, tmp_path, monkeypatch):
    calls = []

    def failing(*a, **k):
        calls.append(1)
        if len(calls) == 3:
            raise OSError("disk full")
        return real(*a, **k)

    real = meshio.write
    monkeypatch.setattr(meshio, "write", failing)
    with pytest.raises(OSError, match="disk full"):
        write_vtk_series(damper_run.model, damper_run.solution, tmp_path / "vtk", sections=6)
    assert list(tmp_path.iterdir()) == []


def test_steady_state_inf_time(steady_run, tmp_path):
    out = write_vtk_series(steady_run.model, steady_run.solution, tmp_path / "vtk", sections=6)
    assert read_pvd(out / "damper.pvd") == [(0.0, "T_0000.vtu"), (1.0, "T_0001.vtu")]  # inf -> its index
    assert json.loads((out / "volumes.json").read_text())["times_s"] == [0.0, None]
    m = meshio.read(out / "T_0001.vtu")
    np.testing.assert_array_equal(m.cell_data["T_K"][0], steady_run.solution.T[1, m.cell_data["volume_id"][0]])


def test_non_finite_temperature_is_refused(damper_run, tmp_path):
    sol = damper_run.solution
    T = sol.T.copy()
    T[3, sol.names.index("g2")] = np.nan
    from dataclasses import replace

    with pytest.raises(ValueError, match="'g2'"):
        write_vtk_series(damper_run.model, replace(sol, T=T), tmp_path / "vtk")
    assert list(tmp_path.iterdir()) == []


def test_a_200_segment_rod(tmp_path):
    model = build_model(load_config().with_overrides(**{"subdivision.rod": 200}))
    sol = run_model(model, "periodic", duration=300.0).solution
    out = write_vtk_series(model, sol, tmp_path / "vtk", sections=8)
    rod = [f"r{i + 1}" for i in range(200)]
    rod_ids = {sol.names.index(n) for n in rod}
    entries = read_pvd(out / "damper.pvd")
    m = meshio.read(out / entries[-1][1])
    vid = m.cell_data["volume_id"][0]
    T = m.cell_data["T_K"][0]
    assert len(rod_ids & set(vid.tolist())) == 200
    np.testing.assert_array_equal(T, sol.T[-1, vid])
    # the rod's profile as ParaView shows it: one value per segment, the solution's, and it varies along the rod
    prof = np.array([T[vid == sol.names.index(n)][0] for n in rod])
    np.testing.assert_array_equal(prof, sol.T[-1, [sol.names.index(n) for n in rod]])
    assert np.ptp(prof) > 1.0


def test_model_and_solution_must_match(damper_run, tmp_path):
    other = build_model(load_config().with_overrides(**{"subdivision.rod": 5}))
    with pytest.raises(ValueError, match="r4"):
        merged_mesh(other, damper_run.solution.names)
    with pytest.raises(ValueError, match="not in the solution"):
        write_vtk_series(other, damper_run.solution, tmp_path / "vtk")


@pytest.mark.parametrize("layout", ["twintube", "monotube"])
def test_any_layout_is_meshed_from_its_parts(layout):
    """Solids and chambers of a layout are rings of the right volume: a part's segment pi (r_out^2 - r_in^2) L,
    a chamber its cross-section times its length (to the 64-gon's area, 0.16 %)."""
    import math

    from fvthermal.damper.config import load_config
    from fvthermal.damper.model import build_model
    from fvthermal.vtk import layout_meshes

    model = build_model(load_config().with_overrides(layout=layout))
    g = model.geometry
    if not hasattr(g, "parts"):
        pytest.skip("the model has no resolved layout")
    meshes = layout_meshes(g, sections=64)
    polygon = 64 / (2 * math.pi) * math.sin(2 * math.pi / 64)
    for part in g.parts.values():
        for i, name in enumerate(part.names):
            L = part.edges[i + 1] - part.edges[i]
            V = math.pi * (part.r_out[i] ** 2 - part.r_in[i] ** 2) * L
            assert meshes[name].volume == pytest.approx(polygon * V, rel=1e-9), name
    fluids = [f for f in g.fluids.values() if f.within]
    assert fluids
    for f in fluids:
        L = f.hi[0] - f.lo[0]
        assert meshes[f.name].volume == pytest.approx(polygon * f.area * L, rel=1e-9), f.name
    assert set(model.volume_names) - {"amb"} <= set(meshes) | {n for n in model.volume_names if n.startswith("clamp.")}
