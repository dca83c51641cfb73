"""Each benchmark script owns one marked section of a report (docs/benchmarks.md when asked) and rewrites only
that section. Without ``--out`` a script writes into a fresh folder, so a run never overwrites the docs."""

from __future__ import annotations

import time
from pathlib import Path

RESULTS = Path("benchmark-results")


def add_out_arguments(parser, report: str = "benchmarks.md"):
    """``--out FILE`` (the report to rewrite: ``--out docs/benchmarks.md`` updates the docs) and ``--out-dir DIR``
    (default: a fresh folder benchmark-results/<date-time>/, holding ``report``)."""
    parser.add_argument("--out", help=f"the Markdown report whose section this run rewrites, e.g. docs/{report} "
                                      f"(default: {report} in --out-dir)")
    parser.add_argument("--out-dir", help=f"folder of the report when --out is not given (default: a fresh folder "
                                          f"{RESULTS}/<date-time>/)")


def report_file(args, report: str = "benchmarks.md") -> Path:
    """The report of a run: ``--out``, or ``report`` in ``--out-dir`` (default: a fresh folder)."""
    if getattr(args, "out", None):
        return Path(args.out)
    folder = Path(args.out_dir) if getattr(args, "out_dir", None) else fresh_folder()
    folder.mkdir(parents=True, exist_ok=True)
    return folder / report


def fresh_folder(root: Path = RESULTS) -> Path:
    """A folder of ``root`` named after the time, that no earlier run wrote."""
    stamp = time.strftime("%Y%m%d-%H%M%S")
    folder, n = root / stamp, 1
    while folder.exists():
        folder, n = root / f"{stamp}-{n}", n + 1
    return folder


def write_section(file: Path, name: str, markdown: str) -> None:
    begin, end = f"<!-- {name}:begin -->", f"<!-- {name}:end -->"
    block = f"{begin}\n{markdown.rstrip()}\n{end}\n"
    text = file.read_text(encoding="utf-8") if file.exists() else ""
    if begin in text and end in text:
        head, rest = text.split(begin, 1)
        tail = rest.split(end, 1)[1].lstrip("\n")
        text = head + block + ("\n" + tail if tail else "")
    else:
        text = (text.rstrip() + "\n\n" if text.strip() else "") + block
    file.parent.mkdir(parents=True, exist_ok=True)
    file.write_text(text, encoding="utf-8")


def machine(packages=("numpy", "scipy", "highspy", "clarabel", "pin")) -> dict:
    """What a benchmark ran on: platform, CPU model and count, load average, package versions."""
    import importlib.metadata
    import os
    import platform

    import pathpacer

    versions = {}
    for dist in packages:
        try:
            versions[dist] = importlib.metadata.version(dist)
        except importlib.metadata.PackageNotFoundError:
            versions[dist] = "not installed"
    cpu = platform.processor() or "?"
    try:
        with open("/proc/cpuinfo") as f:
            cpu = next((line.split(":", 1)[1].strip() for line in f if line.startswith("model name")), cpu)
    except OSError:
        pass
    return {"platform": platform.platform(), "python": platform.python_version(), "cpu": cpu,
            "cpu_count": os.cpu_count(), "versions": versions, "pathpacer": pathpacer.__version__,
            "load_average": os.getloadavg() if hasattr(os, "getloadavg") else None}
