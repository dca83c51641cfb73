"""Sweeps: one job file that stands for many jobs, expanded before validation.

A job mapping with a ``sweep`` key is a template. ``sweep`` is either

- a mapping of dotted keys to lists of values, expanded into every combination (the first key varies
  slowest)::

      sweep:
        limits.torque: [70%, 80%, 90%]
        grid: [100, 200]                  # 3 x 2 = 6 jobs

  A string value with ``*``, ``?`` or ``[`` is a glob pattern of files (relative to the job file's folder),
  one job per file in sorted order: ``path.waypoints_file: parts/*.csv``;
- or a list of mappings, one job each, every mapping setting dotted keys of its own::

      sweep:
        - {robot.model: racer3, limits.torque: 80%}
        - {robot.model: arms/light.urdf, limits.torque: 90%}

Each expanded mapping is the template with those keys set (as the CLI flags set keys) and is validated by
``Job.from_dict`` like any job, so its errors name their key paths; a key the sweep set is named as
``sweep (limits.torque)``. Ids name the values: ``sweep.yaml[limits.torque=70%,grid=100]``.
"""

from __future__ import annotations

import difflib
import glob
import itertools
import json
from pathlib import Path
from typing import Any, Mapping, NamedTuple

from .inputs import InvalidJob, Naming, Validator
from .job import _TOP_KEYS, _with_overrides

SWEEP_KEY = "sweep"
_GLOB_CHARACTERS = "*?["


class Variant(NamedTuple):
    """One job of a sweep: ``suffix`` names its values (``[limits.torque=70%,grid=100]``, ``""`` without a
    sweep), ``data`` is the job mapping without ``sweep``, ``keys`` the dotted keys the sweep set in it."""

    suffix: str
    data: Any
    keys: tuple[str, ...]


def expand(data: Mapping[str, Any], base_dir=None, file=None) -> list[Variant]:
    """The jobs of a job mapping, one per combination of the sweep's values (one without a sweep), each to be
    validated by ``Job.from_dict``.

    ``base_dir``: the folder of glob patterns (default: the working directory); ``file``: the job file named in
    errors. Raises ``InvalidJob`` for a malformed sweep (its key path ``sweep...``)."""
    if not isinstance(data, Mapping) or SWEEP_KEY not in data:
        return [Variant("", dict(data) if isinstance(data, Mapping) else data, ())]
    check = Validator(Naming(Path(file) if file is not None else None))
    template = {key: value for key, value in data.items() if key != SWEEP_KEY}
    sweep = data[SWEEP_KEY]
    base = Path(base_dir) if base_dir is not None else Path.cwd()
    if isinstance(sweep, Mapping) and sweep:
        for key in sweep:
            _check_key(key, f"{SWEEP_KEY}.{key}", check.naming)
        axes = [(key, _values(key, sweep[key], base, check)) for key in sweep]
        variants = [dict(zip([key for key, _ in axes], combination))
                    for combination in itertools.product(*[values for _, values in axes])]
    elif isinstance(sweep, list) and sweep:
        variants = []
        for i, variant in enumerate(sweep):
            if not isinstance(variant, Mapping) or not variant:
                check.fail(f"{SWEEP_KEY}[{i}]", "a mapping of dotted keys to values", variant)
            for key in variant:
                _check_key(key, f"{SWEEP_KEY}[{i}].{key}", check.naming)
            variants.append(dict(variant))
    else:
        check.fail(SWEEP_KEY, "a mapping of dotted keys to lists of values, or a non-empty list of mappings", sweep)
    # _with_overrides copies every mapping on the way to a key it sets: the variants share nothing they change
    return [Variant(_suffix(variant), _with_overrides(dict(template), variant), tuple(variant))
            for variant in variants]


def _values(key, value, base: Path, check: Validator) -> list:
    label = f"{SWEEP_KEY}.{key}"
    if isinstance(value, str) and any(c in value for c in _GLOB_CHARACTERS):
        pattern = value if Path(value).is_absolute() else str(base / value)
        files = sorted(glob.glob(pattern))
        if not files:
            raise InvalidJob(f"{check.naming(label)}: no file matches {value!r} (in {base}); check the pattern and "
                             f"the folder.", key=label, expected="a pattern matching files", value=value)
        return [value if Path(value).is_absolute() else str(Path(f).relative_to(base)) for f in files]
    if not isinstance(value, list) or not value:
        check.fail(label, "a non-empty list of values (or a glob pattern of files, e.g. parts/*.csv)", value)
    return value


def _check_key(key, label: str, naming: Naming):
    top = str(key).split(".")[0]
    if not isinstance(key, str) or top not in _TOP_KEYS:
        close = difflib.get_close_matches(top, _TOP_KEYS, n=1)
        hint = f"; did you mean {close[0]!r}?" if close else ""
        raise InvalidJob(f"{naming(label)}: {top!r} is not a job key{hint} (a sweep sets dotted job keys: "
                         f"{', '.join(_TOP_KEYS)}, e.g. limits.torque).", key=label,
                         expected=f"a dotted key starting with one of {', '.join(_TOP_KEYS)}", value=key)


def _suffix(variant: Mapping[str, Any]) -> str:
    return "[" + ",".join(f"{key}={_shown(value)}" for key, value in variant.items()) + "]"


def _shown(value) -> str:
    return value if isinstance(value, str) else json.dumps(value, separators=(",", ":"))
