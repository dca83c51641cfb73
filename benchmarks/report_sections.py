"""Each benchmark script owns one marked section of docs/benchmarks.md and rewrites only that section."""

from __future__ import annotations

from pathlib import Path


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
