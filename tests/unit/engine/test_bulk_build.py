"""Issue 13: a network of 10^5 volumes is built in bulk (build_many, Network.extend, the vectorised validate). The
bulk path must give the same objects as one at a time and refuse the same bad input with the same message."""

import math

import numpy as np
import pytest

from fvthermal.errors import NetworkError
from fvthermal.network import (Boundary, Conduction, Convection, Liquid, Network, Radiation, SignalGroup, Solid, Source,
                               Advection, build_many)


def _chain(n):
    names = [f"v{i}" for i in range(n)]
    return names, [f"v{i}-v{i + 1}" for i in range(n - 1)], (1.0 + np.arange(n - 1) / n).tolist()


def test_build_many_equals_one_at_a_time():
    names, pnames, G = _chain(50)
    g = SignalGroup("g", lambda t, T: np.ones(200), 200)
    assert build_many(Solid, name=names, C=[2.0] * 50) == [Solid(n, 2.0) for n in names]
    assert build_many(Conduction, name=pnames, a=names[:-1], b=names[1:], G=G) == [
        Conduction(p, a, b, x) for p, a, b, x in zip(pnames, names[:-1], names[1:], G)]
    conv = build_many(Convection, name=pnames, a=names[:-1], b=names[1:], h=g.entries(0, 49), area=g.entries(49, 98))
    assert conv == [Convection(p, a, b, g[i], g[49 + i]) for i, (p, a, b) in enumerate(zip(pnames, names[:-1], names[1:]))]
    rad = build_many(Radiation, name=pnames, a=names[:-1], b="amb", area=g.entries(100, 149), exchange_factor=0.8)
    assert rad[7] == Radiation(pnames[7], names[7], "amb", g[107], 0.8)
    assert g.entries(3, 3) == [] and [s.index for s in g.entries(198, 200)] == [198, 199]
    with pytest.raises(NetworkError, match=r"entries 190\.\.200 outside 0\.\.199"):
        g.entries(190, 201)


@pytest.mark.parametrize("bad, field", [(-1.0, "G [W/K]"), (math.inf, "G [W/K]"), (math.nan, "G [W/K]"), ("x", "G [W/K]")])
def test_build_many_refuses_the_first_bad_element_by_its_own_message(bad, field):
    names, pnames, G = _chain(20)
    G[12] = bad
    with pytest.raises(NetworkError) as one:
        [Conduction(p, a, b, x) for p, a, b, x in zip(pnames, names[:-1], names[1:], G)]
    with pytest.raises(NetworkError) as bulk:
        build_many(Conduction, name=pnames, a=names[:-1], b=names[1:], G=G)
    assert str(bulk.value) == str(one.value) and pnames[12] in str(bulk.value) and field in str(bulk.value)


def test_build_many_refuses_bad_names_and_columns():
    with pytest.raises(NetworkError, match=r"solid name ' ': a non-empty string"):
        build_many(Solid, name=["a", " "], C=[1.0, 1.0])
    with pytest.raises(NetworkError, match=r"C \[J/K\]=0.0, allowed: > 0"):
        build_many(Solid, name=["a", "b"], C=[1.0, 0.0])
    with pytest.raises(NetworkError, match=r"columns of lengths \[2, 3\]"):
        build_many(Solid, name=["a", "b"], C=[1.0, 1.0, 1.0])
    with pytest.raises(NetworkError, match=r"required: \['name', 'a', 'b', 'G'\]"):
        build_many(Conduction, name=["a"], a=["x"], b=["y"])


def test_extend_in_bulk_equals_add_and_refuses_duplicates_alike():
    names, pnames, G = _chain(30)
    one, bulk = Network("one"), Network("bulk")
    for n in names:
        one.add(Solid(n, 1.0))
    bulk.extend(build_many(Solid, name=names, C=1.0))
    assert list(one.volumes.items()) == list(bulk.volumes.items())
    for net in (one, bulk):
        net.add(Boundary("amb", 300.0))
    with pytest.raises(NetworkError, match=r"duplicate name 'amb'"):
        bulk.extend([Solid("w", 1.0), Solid("amb", 1.0)])
    assert "w" in bulk.volumes  # as add one at a time: the elements before the duplicate are in
    with pytest.raises(NetworkError, match=r"duplicate path name 'v1-v2'"):
        bulk.extend(build_many(Conduction, name=[pnames[0], pnames[1], pnames[1]], a="v0", b="v1", G=1.0))


def _valid_net():
    net = Network("t")
    names, pnames, G = _chain(6)
    net.extend(build_many(Solid, name=names, C=1.0))
    net.add(Liquid("oil1", 1.0, 1800.0))
    net.add(Liquid("oil2", 1.0, 1800.0))
    net.add(Boundary("amb", 300.0))
    net.extend(build_many(Conduction, name=pnames, a=names[:-1], b=names[1:], G=G))
    net.add(Convection("v5-amb", "v5", "amb", 10.0, 0.1))
    net.add(Convection("oil1-v0", "oil1", "v0", 10.0, 0.1))
    net.add(Advection("stream", "oil1", "oil2", 0.01))
    net.add(Source("q", "v3", 5.0))
    return net


@pytest.mark.parametrize("edit, message", [
    (lambda n: n.add(Conduction("bad", "v0", "nowhere", 1.0)), r"conduction path 'bad' names unknown end 'nowhere'"),
    (lambda n: n.add(Source("qb", "amb", 1.0)), r"source 'qb' heats boundary 'amb'"),
    (lambda n: n.add(Conduction("loop", "v2", "v2", 1.0)), r"conduction path 'loop' joins 'v2' to itself"),
    (lambda n: (n.add(Boundary("amb2", 290.0)), n.add(Conduction("bb", "amb", "amb2", 1.0))), r"joins two boundaries"),
    (lambda n: n.add(Advection("adv", "oil2", "v1", 0.0)), r"advection 'adv': end 'v1' is not a liquid volume"),
    (lambda n: n.add(Solid("alone", 1.0)), r"volume\(s\) 'alone' have no heat path to any boundary"),
    (lambda n: (n.add(Solid("x1", 1.0)), n.add(Solid("x2", 1.0)), n.add(Conduction("x", "x1", "x2", 1.0))),
     r"volume\(s\) 'x1', 'x2' have no heat path"),
])
def test_validate_refuses_what_the_per_path_checks_refuse(edit, message):
    net = _valid_net()
    net.validate()
    edit(net)
    with pytest.raises(NetworkError, match=message):
        net.validate()


def test_validate_names_the_first_bad_path_in_order():
    net = _valid_net()
    net.add(Conduction("first", "v0", "v0", 1.0))
    net.add(Conduction("second", "v0", "nowhere", 1.0))
    with pytest.raises(NetworkError, match=r"'first' joins 'v0' to itself"):
        net.validate()


def test_a_network_without_boundaries_is_valid_and_every_volume_reached():
    net = Network("closed")
    net.extend(build_many(Solid, name=["a", "b"], C=1.0))
    net.add(Conduction("a-b", "a", "b", 1.0))
    net.validate()
    net.add(Solid("c", 1.0))
    net.validate()  # adiabatic systems are allowed, even with a volume on its own
