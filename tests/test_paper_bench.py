"""`pathpacer bench paper` runs end to end on a small grid and writes the table, the data and the figure."""

import json

from pathpacer.cli import main


def test_bench_paper_runs_end_to_end_on_a_small_grid_into_a_fresh_folder(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    code = main(["bench", "paper", "--grids", "16", "--repeats", "1", "--quiet"])
    assert code == 0
    folder, = tmp_path.iterdir()                              # nothing else written, no docs/ touched
    assert folder.name.startswith("pathpacer-bench-")
    out, data, figure = folder / "paper-table.md", folder / "paper-table.json", folder / "figures" / "paper-fig2.png"
    text = out.read_text()
    assert "the paper's midpoint rule" in text and "the safe rule" in text
    assert "![Fig. 2 redrawn](figures/paper-fig2.png)" in text
    assert figure.stat().st_size > 10_000
    rows = json.loads(data.read_text())["table"]
    assert {(r["path"], r["rule"], r["approach"]) for r in rows} == {
        (p, rule, a) for p in "ABCD" for rule in ("midpoint", "safe") for a in ("conventional", "presented")}
    for row in rows:
        assert row["duration_s"] > 0 and row["compute_time_s"] > 0
        if row["rule"] == "safe":  # what pathpacer returns: repaired until the dense check passes
            assert row["passed"] and row["worst_ratio"] <= 1.001
    smooth = json.loads(data.read_text())["smooth"]
    assert [r["jerk_limited"] for r in smooth] == [False, False, True]
    assert smooth[2]["worst_jerk_ratio"] <= 1.001


def test_bench_rejects_a_bad_grid_list(capsys):
    assert main(["bench", "paper", "--grids", "1"]) == 2
    assert "--grids" in capsys.readouterr().err
