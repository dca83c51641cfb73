"""The compiled core (rust/, built by maturin through `make test`) is importable and is the one of these sources."""

import re
from pathlib import Path

import pathpacer
from pathpacer import _core

ROOT = Path(__file__).resolve().parents[1]


def test_the_extension_is_built_from_this_crate():
    manifest = (ROOT / "rust" / "Cargo.toml").read_text()
    version = re.search(r'^version = "([^"]+)"', manifest, re.M).group(1)
    assert _core.__version__ == version
    assert Path(_core.__file__).parent == Path(pathpacer.__file__).parent
