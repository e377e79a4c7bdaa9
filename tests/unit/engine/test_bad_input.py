"""Bad input is refused with a NetworkError naming the element and the offending value."""

import math

import numpy as np
import pytest

import fvthermal as fv


def base(*extra):
    net = fv.Network("bad input")
    net.add(fv.Solid("body", C=100.0))
    net.add(fv.Boundary("amb", T=300.0))
    net.add(fv.Conduction("body-amb", "body", "amb", G=1.0))
    for e in extra:
        net.add(e)
    return net


@pytest.mark.parametrize(
    "make, pattern",
    [
        (lambda: fv.Solid("rod", C=-5.0), r"solid 'rod'.*C \[J/K\]=-5\.0.*allowed: > 0"),
        (lambda: fv.Solid("rod", C=0.0), r"solid 'rod'.*C \[J/K\]=0\.0.*allowed: > 0"),
        (lambda: fv.Solid("rod", C=math.nan), r"solid 'rod'.*C \[J/K\]=nan.*finite"),
        (lambda: fv.Solid("rod", C=math.inf), r"solid 'rod'.*C \[J/K\]=inf.*finite"),
        (lambda: fv.Solid.from_mass("rod", mass=-1.0, cp=460.0), r"solid 'rod'.*mass \[kg\]=-1\.0"),
        (lambda: fv.Liquid("oil", mass0=-0.1, c0=1800.0), r"liquid 'oil'.*mass0 \[kg\]=-0\.1"),
        (lambda: fv.Liquid("oil", mass0=0.1, c0=0.0), r"liquid 'oil'.*c0 \[J/kg K\]=0\.0"),
        (lambda: fv.Liquid("oil", mass0=0.1, c0=1800.0, c1=math.nan), r"liquid 'oil'.*c1 \[J/kg K\^2\]=nan"),
        (lambda: fv.Gas("n2", mass=0.01, cv=743.0, R=296.8, volume=0.0), r"gas 'n2'.*volume \[m3\]=0\.0"),
        (lambda: fv.Gas("n2", mass=0.01, cv=743.0, R=-1.0, volume=1e-4), r"gas 'n2'.*R \[J/kg K\]=-1\.0"),
        (lambda: fv.Conduction("k", "a", "b", G=-2.0), r"conduction 'k'.*G \[W/K\]=-2\.0.*allowed: >= 0"),
        (lambda: fv.Conduction("k", "a", "b", G=math.inf), r"conduction 'k'.*G \[W/K\]=inf"),
        (lambda: fv.Conduction("k", "a", "b", G="fast"), r"conduction 'k'.*G \[W/K\]='fast'.*not a number"),
        (lambda: fv.Conduction.from_resistances("k", "a", "b", 0.1, -0.2), r"conduction 'k'.*resistance\[1\].*=-0\.2"),
        (lambda: fv.Convection("cv", "a", "b", h=math.nan, area=0.1), r"convection 'cv'.*h \[W/m2 K\]=nan"),
        (lambda: fv.Convection("cv", "a", "b", h=10.0, area=-0.1), r"convection 'cv'.*area \[m2\]=-0\.1"),
        (lambda: fv.Radiation("r", "a", "b", area=0.1, exchange_factor=-0.5), r"radiation 'r'.*exchange_factor \[-\]=-0\.5"),
        (lambda: fv.Advection("adv", "a", "b", mdot=math.nan), r"advection 'adv'.*mdot \[kg/s\]=nan"),
        (lambda: fv.Source("q", "a", Q=math.inf), r"source 'q'.*Q \[W\]=inf"),
        (lambda: fv.Boundary("amb", T=0.0), r"boundary 'amb'.*T \[K\]=0\.0.*allowed: > 0"),
        (lambda: fv.Boundary("amb", T=-20.0), r"boundary 'amb'.*T \[K\]=-20\.0"),
        (lambda: fv.Boundary("amb", T=math.nan), r"boundary 'amb'.*T \[K\]=nan"),
        (lambda: fv.Solid("", C=1.0), r"solid name ''"),
        (lambda: fv.SignalGroup("grp", lambda t, T: np.zeros(2), 0), r"signal group 'grp': size=0"),
    ],
)
def test_bad_parameters_are_refused(make, pattern):
    with pytest.raises(fv.NetworkError, match=pattern):
        make()


def test_network_error_is_a_value_error():
    assert issubclass(fv.NetworkError, ValueError) and issubclass(fv.NetworkError, fv.FvthermalError)


def test_unknown_end_name():
    net = base(fv.Conduction("body-nowhere", "body", "nowhere", G=1.0))
    with pytest.raises(fv.NetworkError, match=r"conduction path 'body-nowhere' names unknown end 'nowhere'"):
        net.compile()
    net = base(fv.Source("heater", "ghost", Q=1.0))
    with pytest.raises(fv.NetworkError, match=r"source path 'heater' names unknown end 'ghost'"):
        net.validate()


@pytest.mark.parametrize(
    "dup, pattern",
    [
        (fv.Solid("body", C=1.0), r"duplicate name 'body'"),
        (fv.Boundary("body", T=300.0), r"duplicate name 'body'"),
        (fv.Solid("amb", C=1.0), r"duplicate name 'amb'"),
        (fv.Conduction("body-amb", "body", "amb", G=2.0), r"duplicate path name 'body-amb'"),
    ],
)
def test_duplicate_names(dup, pattern):
    net = base()
    with pytest.raises(fv.NetworkError, match=pattern):
        net.add(dup)
    assert len(net.volumes) + len(net.boundaries) + len(net.paths) == 3  # nothing half-added


def test_volume_without_path_to_a_boundary():
    net = base(fv.Solid("island", C=10.0), fv.Solid("islet", C=10.0),
               fv.Conduction("island-islet", "island", "islet", G=1.0),
               fv.Source("heater", "island", Q=5.0))  # a source is not a heat path to a boundary
    with pytest.raises(fv.NetworkError, match=r"volume\(s\) 'island', 'islet' have no heat path to any boundary \(amb\)"):
        net.compile()


def test_network_without_volumes():
    net = fv.Network("closed")
    with pytest.raises(fv.NetworkError, match=r"network 'closed' has no volumes"):
        net.compile()
    net.add(fv.Solid("a", C=1.0))
    assert net.compile().nb == 0  # no boundary at all: an adiabatic system, valid (issue 11)


def oil_water():
    return base(
        fv.Liquid("oil", 0.5, 1800.0, 3.0),
        fv.Liquid("water", 0.5, 4180.0, 0.0),
        fv.Convection("oil-body", "oil", "body", h=100.0, area=0.01),
        fv.Convection("water-body", "water", "body", h=100.0, area=0.01),
        fv.Advection("mix", "oil", "water", mdot=0.01),
    )


def test_advection_between_different_fluids():
    with pytest.raises(fv.NetworkError, match=r"advection 'mix': liquids 'oil' and 'water' have different u\(T\)"):
        oil_water().compile()


def test_advection_between_different_fluids_gives_the_values():
    with pytest.raises(fv.NetworkError, match=r"1800.*4180|4180.*1800"):
        oil_water().compile()


def test_advection_needs_liquid_ends_and_paths_need_two_ends():
    net = base(fv.Liquid("oil", 0.5, 1800.0), fv.Convection("oil-body", "oil", "body", h=1.0, area=1.0),
               fv.Advection("leak", "oil", "body", mdot=0.01))
    with pytest.raises(fv.NetworkError, match=r"advection 'leak': end 'body' is not a liquid volume"):
        net.compile()
    with pytest.raises(fv.NetworkError, match=r"conduction path 'loop' joins 'body' to itself"):
        base(fv.Conduction("loop", "body", "body", G=1.0)).compile()
    with pytest.raises(fv.NetworkError, match=r"conduction path 'b-b' joins two boundaries \('amb', 'amb2'\)"):
        base(fv.Boundary("amb2", 310.0), fv.Conduction("b-b", "amb", "amb2", G=1.0)).compile()
    with pytest.raises(fv.NetworkError, match=r"source 'q' heats boundary 'amb'"):
        base(fv.Source("q", "amb", Q=1.0)).compile()


def test_unknown_volume_lookups():
    net = base()
    with pytest.raises(fv.NetworkError, match=r"unknown volume 'nobody'; volumes: body"):
        net.index_of("nobody")
    with pytest.raises(fv.NetworkError, match=r"cannot add 42"):
        net.add(42)
