"""Every shell and Python block of README.md and docs/*.md runs as written, from the repository's root.

Each Markdown file runs in a fresh copy of the repository's root (examples/ and docs/ copied, the rest
linked), its blocks in order, so that one block may use what an earlier one wrote. `pathpacer ...` commands
run in this process (``pathpacer.cli.main``: the same code without an interpreter's start-up each time),
other commands in bash with .venv/bin on the PATH. A command exits 0 unless its line says otherwise
(``# exits 1``); the batches' local pools plan in this process (the ``workspace`` fixture). Fences name their
language: ``sh`` and ``python`` run, ``text`` (output, synopses) and
``yaml`` (shown files) do not; a block that deliberately does not run says why on the line before it:
``<!-- not run: needs ROS 2 -->``. Afterwards no tracked file of examples/ or docs/ may have changed.
"""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

from pathpacer.cli import main

ROOT = Path(__file__).resolve().parents[1]
DOCUMENTS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
LANGUAGES = {"sh", "python", "text", "yaml", "json"}
RUN = {"sh", "python"}
NOT_RUN = re.compile(r"<!--\s*not run:\s*(.+?)\s*-->")
EXITS = re.compile(r"#.*\bexits (\d+)")
COPIED = ("examples", "docs")


@dataclass(frozen=True)
class Block:
    file: Path
    line: int
    language: str
    text: str
    not_run: str | None

    def __str__(self):
        return f"{self.file.relative_to(ROOT)}:{self.line}"


def blocks(file: Path) -> list[Block]:
    lines = file.read_text(encoding="utf-8").splitlines()
    found, i = [], 0
    while i < len(lines):
        opening = re.match(r"^```(\S*)\s*$", lines[i])
        if not opening:
            i += 1
            continue
        end = next(j for j in range(i + 1, len(lines)) if lines[j].startswith("```"))
        before = next((lines[j] for j in range(i - 1, -1, -1) if lines[j].strip()), "")
        marker = NOT_RUN.search(before)
        found.append(Block(file, i + 1, opening.group(1), "\n".join(lines[i + 1:end]) + "\n",
                           marker.group(1) if marker else None))
        i = end + 1
    return found


def commands(text: str) -> list[str]:
    """The commands of a shell block: continuation lines joined, blank lines and comment lines dropped."""
    out, current = [], ""
    for line in text.splitlines():
        current += line[:-1] + " " if line.endswith("\\") else line
        if line.endswith("\\"):
            continue
        if current.strip() and not current.lstrip().startswith("#"):
            out.append(current.strip())
        current = ""
    return out


def _needs_a_shell(command: str) -> bool:
    lexer = shlex.shlex(command, posix=True, punctuation_chars=True)
    lexer.commenters = "#"
    tokens = list(lexer)
    return any(set(token) <= set("|&;<>()") for token in tokens) or "$" in command or "`" in command


def run_command(command: str, workspace: Path, capsys) -> tuple[int, str]:
    if not _needs_a_shell(command) and shlex.split(command, comments=True)[0] == "pathpacer":
        code = main(shlex.split(command, comments=True)[1:])
        out, err = capsys.readouterr()
        return code, out + err
    environment = dict(os.environ, PATH=f"{Path(sys.executable).parent}{os.pathsep}{os.environ.get('PATH', '')}")
    done = subprocess.run(["bash", "-c", command], cwd=workspace, env=environment, capture_output=True, text=True,
                          timeout=300)
    return done.returncode, done.stdout + done.stderr


@pytest.fixture
def workspace(tmp_path, monkeypatch):
    """A copy of the repository's root to run the docs in: examples/ and docs/ copied, the rest linked."""
    for entry in ROOT.iterdir():
        if entry.name in COPIED:
            shutil.copytree(entry, tmp_path / entry.name)
        elif entry.name not in (".git",) and not entry.name.startswith("pathpacer-"):
            (tmp_path / entry.name).symlink_to(entry, target_is_directory=entry.is_dir())
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("MPLBACKEND", "Agg")
    # what makes the docs' batches fast: their local pool plans in this process (tests/test_batch.py runs real
    # pools); the commands and their outputs are the same
    import pathpacer.batch
    monkeypatch.setattr(pathpacer.batch, "local_pool", lambda workers=None: pathpacer.batch.SerialExecutor())
    return tmp_path


def test_every_fence_names_its_language_and_every_block_left_out_says_why():
    for file in DOCUMENTS:
        for block in blocks(file):
            assert block.language in LANGUAGES, f"{block}: a fence needs a language ({', '.join(sorted(LANGUAGES))})"
            if block.not_run is not None:
                assert block.language in RUN, f"{block}: 'not run' marks a block that would run"


@pytest.mark.parametrize("file", DOCUMENTS, ids=lambda f: str(f.relative_to(ROOT)))
def test_the_blocks_of_a_document_run_as_written_from_the_repository_root(file, workspace, capsys):
    runnable = [b for b in blocks(file) if b.language in RUN and b.not_run is None]
    if not runnable:
        pytest.skip(f"{file.name} has no block to run")
    namespace: dict = {"__name__": "__docs__"}
    for block in runnable:
        if block.language == "python":
            try:
                exec(compile(block.text, str(block), "exec"), namespace)
            except Exception as err:
                raise AssertionError(f"{block}: {type(err).__name__}: {err}") from err
            capsys.readouterr()
            continue
        for command in commands(block.text):
            expected = EXITS.search(command)
            code, output = run_command(command, workspace, capsys)
            assert code == (int(expected.group(1)) if expected else 0), \
                f"{block}: `{command}` exited {code}:\n{output[-3000:]}"
    for name in tracked(*COPIED):
        original, copy = ROOT / name, workspace / name
        assert copy.is_file() and copy.read_bytes() == original.read_bytes(), \
            f"the blocks of {file.name} change or remove {name}, a file of the repository"


def tracked(*folders) -> list[str]:
    """The files of ``folders`` under version control (every file there outside a git checkout)."""
    listed = subprocess.run(["git", "ls-files", "--", *folders], cwd=ROOT, capture_output=True, text=True)
    if listed.returncode == 0 and listed.stdout.strip():
        return listed.stdout.split()
    return [str(f.relative_to(ROOT)) for folder in folders for f in (ROOT / folder).rglob("*") if f.is_file()]


def synopsis() -> dict[str, set[str]]:
    """The flags of each subcommand in README.md's synopsis (the ``text`` block of `pathpacer plan [JOB...`); a
    group of flags given once (``ROBOT FLAGS: [...]``, ``TOOL FLAGS: [...]``) counts for the subcommands that name it."""
    block = next(b for b in blocks(ROOT / "README.md") if b.language == "text" and b.text.startswith("pathpacer plan"))
    flags: dict[str, set[str]] = {}
    groups: dict[str, set[str]] = {}
    takes: set[tuple[str, str]] = set()
    command = group = None
    for line in block.text.splitlines():
        if line.startswith("pathpacer "):
            command, group = line.split()[1], None
        elif re.match(r"^[A-Z ]+ FLAGS:", line):
            command, group = None, line.split(":", 1)[0]
        found = set(re.findall(r"(?<![\w-])--[a-z][a-z-]*", line))
        if command is not None:
            flags.setdefault(command, set()).update(found)
            takes |= {(command, name) for name in re.findall(r"\[([A-Z ]+ FLAGS)\]", line)}
        elif group is not None:
            groups.setdefault(group, set()).update(found)
    for command, name in takes:
        flags[command] |= groups.get(name, set())
    return flags


def test_the_help_of_every_subcommand_has_the_flags_of_the_readme_synopsis_and_a_description():
    from pathpacer.cli import build_parser
    subcommands = build_parser()._subparsers._group_actions[0].choices
    documented = synopsis()
    assert set(documented) == set(subcommands)
    for name, parser in subcommands.items():
        assert parser.description, f"`pathpacer {name} --help` has no description"
        options = [[o for o in action.option_strings if o.startswith("--")] for action in parser._actions
                   if action.option_strings and "--help" not in action.option_strings]
        everything = {o for group in options for o in group}
        for group in options:
            assert documented[name] & set(group), f"README's synopsis of `pathpacer {name}` lacks {group[0]}"
        assert documented[name] <= everything, \
            f"README's synopsis of `pathpacer {name}` has {sorted(documented[name] - everything)}, which its help has not"


def test_the_complete_job_example_of_the_docs_is_the_shipped_examples_job_yaml():
    import yaml
    text = (ROOT / "docs" / "job-file.md").read_text(encoding="utf-8")
    after = text.split("[examples/job.yaml](../examples/job.yaml)", 1)[1]
    shown = next(b for b in blocks(ROOT / "docs" / "job-file.md") if b.language == "yaml" and b.text in after)
    assert yaml.safe_load(shown.text) == yaml.safe_load((ROOT / "examples" / "job.yaml").read_text())
