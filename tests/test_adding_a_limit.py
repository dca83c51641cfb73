"""docs/adding-a-limit.md's example kind runs as written: a limit of one's own through Limits(extra=[...])."""

import re
from pathlib import Path

import numpy as np

import pathpacer as pp

GUIDE = Path(__file__).resolve().parents[1] / "docs" / "adding-a-limit.md"


def test_the_guides_example_kind_plans_and_holds(capsys):
    code = re.findall(r"```python\n(.*?)```", GUIDE.read_text(), flags=re.S)
    assert len(code) == 1
    namespace = {}
    exec(compile(code[0], str(GUIDE), "exec"), namespace)
    assert "joint-space speed" in capsys.readouterr().out
    kind = namespace["JointSpaceSpeed"](3.0)
    # it is a kind like the others: the SOCP takes it too, and an infeasible job names it
    result = pp.plan(namespace["path"], pp.Limits(extra=[kind]), robot=namespace["robot"], method="socp", grid=60)
    assert np.linalg.norm(result.sample(0.001).qd, axis=1).max() <= 3.0 * (1 + 1e-3)
    try:
        pp.plan(namespace["path"], pp.Limits(extra=[kind]), robot=namespace["robot"], start_speed=0.3)
    except pp.Infeasible as err:
        assert err.limit == "joint-space speed" and "rad/s" in str(err)
    else:
        raise AssertionError("a start speed above the cap plans")


def test_the_joint_limits_fields_and_units_are_the_registrys():
    """What limits.py spells out for the joint kinds (Limits' fields, QUANTITIES, the units) is the registry's, so
    that the CLI and job files, which read the registry, and Limits agree."""
    from dataclasses import fields

    from pathpacer.kinds import JOINT_KINDS
    from pathpacer.limits import QUANTITIES, UNITS, unit
    assert QUANTITIES == tuple(JOINT_KINDS)
    names = {f.name for f in fields(pp.Limits)}
    for name, kind in JOINT_KINDS.items():
        assert {name, f"min_{name}"} <= names
        assert UNITS[name] == unit(name, "revolute") == kind.spelling.unit
        assert kind.spelling.flag == f"--max-{name}"
