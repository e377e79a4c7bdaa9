"""Network.connection_table: one row per path, with its type, ends and current value."""

import re

import numpy as np

import fvthermal as fv


def network():
    net = fv.Network("table")
    net.add(fv.Solid("rod", C=100.0))
    net.add(fv.Liquid("oil_up", 0.3, 1800.0))
    net.add(fv.Liquid("oil_down", 0.3, 1800.0))
    net.add(fv.Gas("n2", 0.01, 743.0, 296.8, volume=lambda t, T: 1e-4 * (1 + 0.1 * t), volume_rate=1e-5))
    net.add(fv.Boundary("air", 300.0))
    net.add(fv.Conduction("rod-air", "rod", "air", G=2.5))
    net.add(fv.Convection("oil_up-rod", "oil_up", "rod", h=lambda t, T: 100.0 + t, area=0.02))
    net.add(fv.Radiation("n2-air", "n2", "air", area=0.01, exchange_factor=0.5))
    net.add(fv.Conduction("n2-oil_down", "n2", "oil_down", G=0.7))
    net.add(fv.Conduction("oil_down-rod", "oil_down", "rod", G=0.7))
    net.add(fv.Advection("stroke_flow", "oil_up", "oil_down", mdot=lambda t, T: -0.002 * t))
    net.add(fv.Source("damping", "oil_up", Q=42.0))
    return net


def rows(table):
    return {line.split()[0]: line.split() for line in table.splitlines()[2:]}


def test_every_path_listed_with_type_and_ends():
    net = network()
    table = net.connection_table()
    lines = table.splitlines()
    assert lines[0].startswith("table: 4 volumes, 1 boundary, 7 paths (t = 0 s)")
    r = rows(table)
    for name, p in net.paths.items():
        assert name in r, name
        assert r[name][1] == p.kind
        if isinstance(p, fv.Source):
            assert r[name][2:4] == ["-", p.volume]
        else:
            assert r[name][2:4] == [p.a, p.b]
    assert r["n2.work"][1:3] == ["gas", "work"]
    assert len(r) == len(net.paths) + 1  # the gas work row


def test_values_are_evaluated_at_t_and_T():
    net = network()
    r = rows(net.connection_table(t=10.0, T=np.array([350.0, 320.0, 330.0, 400.0])))
    assert "G = 2.5 W/K" in " ".join(r["rod-air"])
    assert "hA = 2.2 W/K" in " ".join(r["oil_up-rod"])  # h(10) = 110, A = 0.02
    assert "mdot = -0.02 kg/s" in " ".join(r["stroke_flow"])
    assert "Q = 42 W" in " ".join(r["damping"])
    g_lin = fv.SIGMA * 0.5 * 0.01 * (400.0**2 + 300.0**2) * (400.0 + 300.0)
    shown = float(re.search(r"G_lin = ([0-9.e+-]+) W/K", " ".join(r["n2-air"])).group(1))
    assert shown == float(f"{g_lin:.4g}")
    assert "V = 0.0002 m3" in " ".join(r["n2.work"])  # V(10) = 1e-4 (1 + 1)
