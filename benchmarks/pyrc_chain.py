"""The rod chain of benchmarks/run.py (``rod_chain``) built and solved with PyRC (https://pyrc.de, PyPI ``pyrc``).

Run by ``benchmarks/run.py`` in its own process when ``import pyrc`` works there, or as a script with an
interpreter that has PyRC (``FVTHERMAL_PYRC_PYTHON=/path/to/python``); prints one JSON object:
``{"setup_s", "solve_s", "wall_s", "t", "T", "settings", "pyrc_version"}`` (T: rows at t, volumes along the rod).

The chain is built the way PyRC's own validation models (``pyrc.validation``) build theirs: geometric ``Node`` cells
of a ``Solid`` (their capacity ``rho c V`` from the cell), ``Resistor`` objects between neighbours and from every
node to one ``FluidBoundaryConditionGeometric`` (the ambient), an ``InternalHeatSource`` of ``q`` W in the first node;
then ``RCNetwork.create_network`` and ``solve_network`` (PyRC's solve_ivp wrapper) with its ``SolveSettings``.
The resistances are the same numbers as the engine's (conduction ``dx / (k A)``, convection ``1 / (h P dx)``).
"""

from __future__ import annotations

import json
import sys
import tempfile
import time

import numpy as np


def _version():
    from importlib.metadata import PackageNotFoundError, version

    try:
        return version("pyrc")
    except PackageNotFoundError:
        return None


def run(N=1000, span=6000.0, n_out=61, *, L=1.0, k=50.0, A=1e-4, rho_c=3.8e6, h=10.0, perimeter=0.01, T_amb=293.15,
        q=2.0, method="BDF", rtol=1e-4, atol=1e-8, max_step=None):
    from pyrc.core.components.resistor import Resistor
    from pyrc.core.components.templates import RCObjects, RCSolution, Solid
    from pyrc.core.inputs import FluidBoundaryConditionGeometric
    from pyrc.core.network import RCNetwork
    from pyrc.core.nodes import Node
    from pyrc.core.settings import Settings, SolveSettings

    t0 = time.perf_counter()
    dx = L / N
    save = tempfile.mkdtemp(prefix="pyrc_chain_")
    solve_settings = SolveSettings(method=method, rtol=rtol, atol=atol, max_step=max_step or span,
                                   save_interval=1, max_saved_steps=int(1e6))
    settings = Settings(calculate_static=False, use_weather_data=False, weather_data_path=None, save_folder_path=save,
                        save_all_x_seconds=span / (n_out - 1), solve_settings=solve_settings)
    rc_objects = RCObjects()
    rc_solution = RCSolution(rc_objects=rc_objects)

    class Chain(RCNetwork):
        def _create_network(self, *args, **kwargs):
            mat = Solid("rod", thermal_conductivity=k, density=rho_c / 1000.0, heat_capacity=1000.0)
            side = float(np.sqrt(A))
            nodes = [Node(material=mat, temperature=T_amb, position=np.array([(i + 0.5) * dx, 0.0, 0.0]),
                          delta=(dx, side, side), rc_objects=rc_objects, rc_solution=rc_solution,
                          **({"internal_heat_source": True, "power": q} if i == 0 else {}))
                     for i in range(N)]
            amb = FluidBoundaryConditionGeometric(temperature=T_amb, position=np.array([0.5 * L, 1.0, 0.0]),
                                                  rc_objects=rc_objects, rc_solution=rc_solution)
            res = []
            for i in range(N - 1):
                r = Resistor(resistance=dx / (k * A))
                r.connect(nodes[i])
                r.connect(nodes[i + 1])
                res.append(r)
            for nd in nodes:
                r = Resistor(resistance=1.0 / (h * perimeter * dx))
                amb.connect(r)
                r.connect(nd, direction=(0, 1, 0), node_direction_points_to=amb)
                res.append(r)
            rc_objects.set_lists(capacitors=nodes, resistors=res, boundaries=[amb])

    net = Chain(save_to_pickle=False, load_from_pickle=False, load_solution=False, settings=settings,
                rc_objects=rc_objects, rc_solution=rc_solution, num_cores_jacobian=1, continue_canceled=False)
    net.create_network()
    t1 = time.perf_counter()
    net.solve_network(t_span=(0.0, span), check_courant=False)
    t2 = time.perf_counter()
    t = np.asarray(rc_solution.t, float)
    T = np.asarray(rc_solution.temperature_vectors, float)
    return {"setup_s": t1 - t0, "solve_s": t2 - t1, "wall_s": t2 - t0, "t": t.tolist(), "T": T.tolist(),
            "settings": {"method": method, "rtol": rtol, "atol": atol, "max_step": max_step or span},
            "pyrc_version": _version()}


if __name__ == "__main__":
    kw = json.loads(sys.argv[1]) if len(sys.argv) > 1 else {}
    print(json.dumps(run(**kw)))
