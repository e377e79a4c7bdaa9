"""The compiler's bulk paths (C loops, one sort by kind, the ends validate() computed, the pattern from the entries
off the diagonal) give what the plain per-path definitions give: the paths of each kind in the network's order, their
end indices by name, each coefficient's constants and signal entries, and every Jacobian entry's place in the pattern."""

import numpy as np
import pytest

from fvthermal.network import (Advection, Boundary, Conduction, Convection, Junction, Liquid, Network, Radiation,
                               SignalGroup, Solid, Source)


def _network(n_sources):
    """Paths of every kind interleaved, constants and entries of two signal groups mixed, sources scattered."""
    rng = np.random.default_rng(7)
    f = lambda t, T: np.ones(40)  # noqa: E731
    g1, g2 = SignalGroup("g1", f, 40), SignalGroup("g2", f, 40)
    net = Network("mixed")
    for i in range(30):
        net.add(Solid(f"s{i}", C=10.0 + i))
    net.add(Liquid("l0", mass0=1.0, c0=2000.0))
    net.add(Junction("j0"))
    net.add(Liquid("l1", mass0=1.5, c0=2000.0))
    net.add(Boundary("amb", 300.0))
    names = [*(f"s{i}" for i in range(30)), "l0", "j0", "l1"]
    k = 0
    for i in range(29):
        a, b = f"s{i}", f"s{i + 1}"
        net.add(Conduction(f"c{i}", a, b, G=float(rng.uniform(0.1, 2.0)) if i % 3 else g1[i]))
        if i % 4 == 0:
            net.add(Convection(f"h{i}", a, "amb", h=g1[30 + i // 4], area=0.01 * (i + 1)))
        if i % 5 == 1:
            net.add(Radiation(f"r{i}", a, "amb", area=0.02, exchange_factor=0.8))
        if i % 7 == 3:
            net.add(Conduction(f"x{i}", a, names[int(rng.integers(0, len(names)))] if i != 3 else "j0", G=g2[i]))
        if k < n_sources and i % max(1, 29 // max(n_sources, 1)) == 0:
            net.add(Source(f"q{k}", a, Q=1.0 + k))
            k += 1
    net.add(Convection("l0-s5", "l0", "s5", h=5.0, area=0.1))
    net.add(Convection("l1-s9", "l1", "s9", h=g2[5], area=g2[6]))
    net.add(Advection("l0-l1", "l0", "l1", mdot=g2[7]))
    net.add(Conduction("j0-s0", "j0", "s0", G=3.0))
    while k < n_sources:
        net.add(Source(f"q{k}", f"s{k % 30}", Q=0.5))
        k += 1
    return net


def _reference(net):
    """The per-path definitions: the exchange paths of each kind in order and their end indices by name."""
    index = {nm: i for i, nm in enumerate([*net.volumes, *net.boundaries])}
    by_kind = {}
    for p in net.paths.values():
        if not isinstance(p, Source):
            by_kind.setdefault(p.kind, []).append(p)
    return index, by_kind


def _coef_reference(specs):
    """A coefficient array's constants and (group, positions, entries), one spec at a time."""
    const, groups = np.zeros(len(specs)), {}
    for i, s in enumerate(specs):
        if hasattr(s, "group"):
            groups.setdefault(s.group, ([], []))
            groups[s.group][0].append(i)
            groups[s.group][1].append(s.index)
        else:
            const[i] = float(s)
    return const, groups


@pytest.mark.parametrize("n_sources", [0, 3, 20])  # none, a few (slices), many (a mask)
def test_paths_by_kind_their_ends_and_coefficients_equal_the_per_path_definitions(n_sources):
    net = _network(n_sources)
    system = net.compile()
    index, by_kind = _reference(net)
    fields = {"conduction": ("G",), "convection": ("h", "area"), "radiation": ("exchange_factor", "area"),
              "advection": ("mdot",)}
    for kind in ("conduction", "convection", "radiation", "advection"):
        paths = by_kind.get(kind, [])
        assert system.path_names[kind] == [p.name for p in paths]
        assert system.a[kind].dtype == np.int64 and system.b[kind].dtype == np.int64
        assert system.a[kind].tolist() == [index[p.a] for p in paths]
        assert system.b[kind].tolist() == [index[p.b] for p in paths]
        for j, f in enumerate(fields[kind]):
            coef = system._coef[kind][j]
            const, groups = _coef_reference([getattr(p, f) for p in paths])
            assert np.array_equal(coef.const, const)
            assert [(g.name, pos.tolist(), idx.tolist()) for g, pos, idx in coef.groups] == \
                [(g.name, pos, idx) for g, (pos, idx) in groups.items()]
    srcs = [p for p in net.paths.values() if isinstance(p, Source)]
    assert system.source_names == [p.name for p in srcs]
    assert system.source_vol.tolist() == [index[p.volume] for p in srcs]
    vols = list(net.volumes.values())
    assert system.kinds.tolist() == [v.kind for v in vols]
    assert np.array_equal(system.c0, [getattr(v, "C", getattr(v, "c0", 1.0)) for v in vols])


def test_every_jacobian_entry_sits_at_its_row_and_column_of_the_pattern():
    system = _network(3).compile()
    n, A, B = system.n, system.A_all, system.B_all
    col = np.repeat(np.arange(n), np.diff(system._pat_indptr))
    row = system._pat_indices
    p = system._j_path
    end = np.where(system._j_sign > 0, B[p], A[p])
    dep = np.where(system._j_which == 0, A[p], B[p])
    assert len(p) and np.all(end < n) and np.all(dep < n)
    assert np.array_equal(row[system._j_pos], end) and np.array_equal(col[system._j_pos], dep)
    assert np.array_equal(row[system._j_diagpos], np.arange(n)) and np.array_equal(col[system._j_diagpos], np.arange(n))
    # the pattern holds exactly the diagonal and the entries of the paths (each once)
    want = set(zip(end.tolist(), dep.tolist())) | {(i, i) for i in range(n)}
    assert len(row) == len(want) == system.nnz and set(zip(row.tolist(), col.tolist())) == want
    # and the assembled Jacobian is the finite-difference derivative of the energy rates (linear paths: exact)
    T = np.linspace(290.0, 330.0, n)
    coefs = system.coefficients(0.0, T)
    J = system.jacobian(coefs, system.extended(0.0, T)).toarray()
    h = 1e-3
    for i in (0, 7, n - 1):
        dT = np.zeros(n)
        dT[i] = h
        fd = (system.energy_rate(coefs, system.extended(0.0, T + dT))[0]
              - system.energy_rate(coefs, system.extended(0.0, T - dT))[0]) / (2 * h)
        assert np.allclose(J[:, i], fd, rtol=1e-6, atol=1e-6 * np.abs(fd).max())
