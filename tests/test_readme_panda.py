"""README's Panda example runs as written, from the repository's root, and plans within the datasheet limits."""

from __future__ import annotations

import re
import shutil
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def readme_block(heading: str) -> str:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    section = text[text.index(heading):]
    return re.search(r"```python\n(.*?)```", section, re.S).group(1)


def test_the_readme_panda_example_runs_as_written(tmp_path, monkeypatch, capsys):
    shutil.copytree(ROOT / "examples", tmp_path / "examples")
    monkeypatch.chdir(tmp_path)                       # the repository's root, as far as the example sees
    names: dict = {}
    exec(compile(readme_block("### Your own arm: a Panda from its URDF"), "README.md", "exec"), names)
    result, panda = names["result"], names["panda"]
    printed = capsys.readouterr().out
    assert "7 planned joints" in printed and "locked (2): panda_finger_joint1 = 0 m" in printed
    assert result.report.passed and result.positions.passed
    assert {"velocity", "acceleration", "jerk", "torque"} <= set(result.limits)
    assert np.allclose(result.limits["acceleration"].upper, [15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0])
    assert max(c.ratio for c in result.report.checks if c.limit == "acceleration") > 0.99   # it binds
    assert (tmp_path / "panda.csv").is_file()
    assert not any("acceleration" in note for note in result.notes)
