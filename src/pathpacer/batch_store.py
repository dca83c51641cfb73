"""Where a batch keeps each job's outputs: one folder per job, named by the job's content hash.

``job_key(job)`` hashes what decides the plan: the job's keys (output file names without their folders), the
content of its waypoint and URDF files, and pathpacer's version. ``JobStore(out_dir)`` writes a job's files,
its replayable ``job.yaml`` and ``record.json`` into a hidden folder and renames that folder to
``out_dir/<key>`` in one step, so a folder under its key is always complete; ``load(key)`` gives back the
stored record if the folder and every file it lists (with its size) are there.
"""

from __future__ import annotations

import hashlib
import json
import os
import shutil
import tempfile
import uuid
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

RECORD_FILE = "record.json"
JOB_FILE = "job.yaml"
KEY_LENGTH = 16        # hex digits of the SHA-256: 64 bits
_FILE_HASHES: dict[tuple[str, int, int], str] = {}


def job_key(job) -> str:
    """The content hash of a ``Job`` (16 hex digits): equal for jobs that plan the same motion and write files
    of the same names, whatever their folders; a change in a waypoint or URDF file changes it."""
    from . import __version__

    data = job.to_dict()
    output = data.get("output", {})
    if "trajectory" in output:
        output["trajectory"] = [Path(f).name for f in output["trajectory"]]
    if "plot" in output:
        output["plot"] = Path(output["plot"]).name
    path = data["path"]
    if "waypoints_file" in path:
        path["waypoints_file"] = {"sha256": _file_hash(path["waypoints_file"])}
    robot = data.get("robot")
    if robot is not None:
        model = robot["model"] if isinstance(robot, Mapping) else robot
        if Path(model).is_absolute():
            model = {"sha256": _file_hash(model)}
        data["robot"] = dict(robot, model=model) if isinstance(robot, Mapping) else model
    data["pathpacer"] = __version__
    text = json.dumps(data, sort_keys=True, separators=(",", ":"), default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:KEY_LENGTH]


def _file_hash(name) -> str:
    """SHA-256 of a file's content ("missing" if there is none: the plan will say so), cached by size and time."""
    try:
        stat = os.stat(name)
    except OSError:
        return "missing"
    cache_key = (str(name), stat.st_size, stat.st_mtime_ns)
    if cache_key not in _FILE_HASHES:
        _FILE_HASHES[cache_key] = hashlib.sha256(Path(name).read_bytes()).hexdigest()
    return _FILE_HASHES[cache_key]


class JobStore:
    """The folder ``out_dir`` of a batch: ``out_dir/<key>/`` holds one job's files, job.yaml and record.json."""

    def __init__(self, out_dir):
        self.root = Path(out_dir)

    def folder(self, key: str) -> Path:
        return self.root / key

    def load(self, key: str) -> dict | None:
        """The stored record of ``key`` (output names made absolute), or None unless it is complete."""
        folder = self.folder(key)
        try:
            record = json.loads((folder / RECORD_FILE).read_text())
        except (OSError, ValueError):
            return None
        files = record.get("files")
        if record.get("key") != key or not isinstance(files, Mapping):
            return None
        for name, size in files.items():
            file = folder / name
            if not file.is_file() or file.stat().st_size != size:
                return None
        record["outputs"] = [str(folder / name) for name in files]
        return record

    def save(self, key: str, record: Mapping[str, Any], files: Mapping[str, bytes], job=None) -> list[Path]:
        """Write ``files`` (name to content), the job (outputs pointing at them) and the record, all at once:
        the folder appears under its key complete or not at all. Returns the output files."""
        self.root.mkdir(parents=True, exist_ok=True)
        final = self.folder(key)
        partial = Path(tempfile.mkdtemp(prefix=f".partial-{key}-", dir=self.root))
        try:
            for name, content in files.items():
                (partial / name).write_bytes(content)
            if job is not None:
                output = replace(job.output, trajectory=tuple(final / Path(f).name for f in job.output.trajectory),
                                 plot=final / job.output.plot.name if job.output.plot is not None else None)
                replace(job, output=output).save(partial / JOB_FILE)
            stored = dict(record, key=key, files={name: len(content) for name, content in files.items()})
            stored.pop("outputs", None)
            (partial / RECORD_FILE).write_text(json.dumps(stored, indent=1, default=str) + "\n")
            self._publish(partial, final)
        finally:
            if partial.exists():
                shutil.rmtree(partial, ignore_errors=True)
        return [final / name for name in files]

    def _publish(self, partial: Path, final: Path):
        if final.exists():            # an incomplete or outdated folder (--force): moved aside, then removed
            aside = self.root / f".old-{final.name}-{uuid.uuid4().hex[:8]}"
            os.rename(final, aside)
            os.rename(partial, final)
            shutil.rmtree(aside, ignore_errors=True)
        else:
            try:
                os.rename(partial, final)
            except OSError:
                if not final.is_dir():    # else another run wrote the same job just now: its folder is as good
                    raise
