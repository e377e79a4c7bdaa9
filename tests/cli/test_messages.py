"""Messages with meaning (issue 21): the validity warning says what it means and what to do; refine warns when
the observed order is far from the scheme's; road lists its files; plot says when it replaces PNGs."""

from fvthermal.damper.report import validity_message
from fvthermal.refinement import FORMAL_ORDER, convergence


def test_validity_message_says_what_it_means_and_what_to_do():
    fr = {"rco-r1": 1.0, "rco-pt": 1.0, "rt1-amb": 0.25, "g2-amb": 0.0}
    msg = validity_message(fr, "paper")
    head, meaning, todo = msg.splitlines()
    assert "3 of 4 convection paths (2 of them all the time)" in head and "rco-r1 100 %" in head
    assert "beyond" in meaning and "docs/model.md §7" in meaning and "energy balance is unaffected" in meaning
    assert "--physics recommended" in todo and "validity_outside_fraction" in todo
    assert "--physics recommended" not in validity_message(fr, "recommended")
    assert validity_message({"a": 0.0}, "paper") == "" == validity_message({}, "paper")


def test_refine_marks_an_order_far_from_the_schemes_as_unreliable():
    h = [0.1, 0.2, 0.4]
    good = convergence([1.0 + 0.5 * x**2 for x in h], h, formal_order=FORMAL_ORDER)
    assert good.reliable and abs(good.observed_order - 2.0) < 1e-9 and good.note == ""
    # p = 0.04: each coarsening changes the value by nearly the same amount, the "converged" value is far away
    bad = convergence([1.0 + x**0.04 for x in h], h, formal_order=FORMAL_ORDER)
    assert abs(bad.observed_order - 0.04) < 1e-6
    assert not bad.reliable and "NOT reliable" in bad.note and "0.04" in bad.note
    assert convergence([1.0 + x**0.04 for x in h], h).reliable  # without a formal order: no judgement


def test_road_lists_the_files_it_wrote(tmp_path, capsys):
    from fvthermal.cli import main

    out = tmp_path / "drive"
    assert main(["road", "--duration", "2", "--quiet", "--out", str(out)]) == 0
    text = capsys.readouterr().out
    listed = text.split(f"result folder: {out}", 1)[1].split()
    assert listed == sorted(p.name for p in out.iterdir())
    assert "summary.json" in listed and "probes_fl.csv" in listed
