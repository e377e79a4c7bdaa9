"""The README's quoted numbers come from the commands (scripts/readme_numbers.py): every section has its block,
and the fast ones agree with what the commands print now (times masked: they depend on the machine)."""

import pathlib

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_every_section_has_its_block_in_the_readme(repo_script):
    rn = repo_script("scripts/readme_numbers.py")
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    for name in rn.SECTIONS:
        assert rn.block(text, name), name
        assert "measured: " in rn.block(text, name)  # the time is the script's measurement, not a typed number


def test_the_readme_sweep_table_is_what_the_sweep_command_prints(repo_script):
    rn = repo_script("scripts/readme_numbers.py")
    assert rn.check(rn.FAST) == []


def test_check_reports_a_drifted_number(repo_script):
    rn = repo_script("scripts/readme_numbers.py")
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    old = rn.block(text, "sweep")
    row = next(line for line in old.splitlines() if line.startswith("| 0 | 20 |"))
    drifted = text.replace(row, row.replace("| 0 | 20 | ", "| 0 | 20 | 99.9 | ", 1).rsplit(" |", 2)[0] + " |", 1)
    rn.SECTIONS["sweep"] = lambda: old  # what the command prints (without running it again)
    assert rn.check(["sweep"], text=text) == []
    problems = rn.check(["sweep"], text=drifted)
    assert len(problems) == 1 and "99.9" in problems[0]
