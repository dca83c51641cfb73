"""Batch planning: sweeps, plan_many on a local pool and on Dask, nothing lost, nothing done twice."""

from __future__ import annotations

import csv
import os
import signal
import socket
import subprocess
import sys
import time
from concurrent.futures import Future
from pathlib import Path

import distributed
import pytest
import yaml

import pathpacer as pp
from pathpacer.batch import JobStatus, SerialExecutor, load_jobs, local_pool, plan_many, write_table
from pathpacer.cli import main
from pathpacer.demo import write_waypoints
from pathpacer.errors import MissingDependency
from pathpacer.job import InvalidJob
from pathpacer.sweep import expand

REPOSITORY = Path(__file__).resolve().parents[1]
SWEEP_EXAMPLE = REPOSITORY / "examples" / "sweep.yaml"
WAYPOINTS = [[0.2, -0.5], [0.8, 0.3], [1.4, 0.9]]


def planar_job(**changes) -> dict:
    data = {"robot": "planar2", "path": {"waypoints": WAYPOINTS}, "grid": 30}
    data.update(changes)
    return data


def write_job(folder: Path, name: str, data: dict) -> Path:
    (folder / name).write_text(yaml.safe_dump(data, sort_keys=False))
    return folder / name


class CountingExecutor(SerialExecutor):
    """Runs tasks in this process and remembers how many jobs each carried."""

    def __init__(self):
        self.task_sizes: list[int] = []

    def submit(self, fn, /, *args, **kwargs) -> Future:
        self.task_sizes.append(len(args[0]))
        return super().submit(fn, *args, **kwargs)


def read_table(file) -> list[dict]:
    with open(file, newline="") as stream:
        return list(csv.DictReader(stream))


def run(capsys, *argv):
    code = main([str(a) for a in argv])
    out, err = capsys.readouterr()
    assert "Traceback" not in out + err
    return code, out, err


# ------------------------------------------------------------------------------------------- sweeps

def test_a_sweep_expands_into_every_combination_with_ids_naming_the_values():
    data = yaml.safe_load(SWEEP_EXAMPLE.read_text())
    variants = expand(data)
    assert [v.suffix for v in variants] == [f"[limits.torque={t},grid={g}]" for t in ("70%", "80%", "90%")
                                            for g in (100, 200)]
    jobs = load_jobs(SWEEP_EXAMPLE)
    assert [job_id for job_id, _ in jobs] == [f"{SWEEP_EXAMPLE}{v.suffix}" for v in variants]
    assert [(job.limits["torque"].scale, job.grid) for _, job in jobs] == [
        (0.7, 100), (0.7, 200), (0.8, 100), (0.8, 200), (0.9, 100), (0.9, 200)]
    assert all(job.path.paper == "A" and job.robot.model == "racer3" for _, job in jobs)


def test_a_sweep_over_a_glob_of_waypoint_files_and_a_list_of_variants(tmp_path):
    (tmp_path / "parts").mkdir()
    for name in ("b.csv", "a.csv", "c.txt"):
        write_waypoints(tmp_path / "parts" / name, WAYPOINTS)
    template = planar_job(path={"waypoints_file": "unused.csv"})
    file = write_job(tmp_path, "parts.yaml", dict(template, sweep={"path.waypoints_file": "parts/*.csv"}))
    jobs = load_jobs(file)
    assert [job.path.waypoints_file for _, job in jobs] == [tmp_path / "parts" / "a.csv", tmp_path / "parts" / "b.csv"]
    assert jobs[0][0] == f"{file}[path.waypoints_file=parts/a.csv]"
    variants = expand(dict(planar_job(), sweep=[{"limits.velocity": 2.0}, {"robot.model": "planar2", "grid": 20}]))
    assert [v.suffix for v in variants] == ["[limits.velocity=2.0]", "[robot.model=planar2,grid=20]"]
    assert variants[1].data["robot"] == {"model": "planar2"} and variants[1].data["grid"] == 20
    assert "limits" not in variants[1].data and "sweep" not in variants[0].data


def test_each_expanded_job_is_validated_alone_and_its_errors_name_the_sweep_and_the_key(tmp_path):
    file = write_job(tmp_path, "bad.yaml", planar_job(sweep={"limits.velocity": [2.0, -1.0]}))
    records = plan_many([file], SerialExecutor())
    assert [r.status for r in records] == [JobStatus.OK, JobStatus.INVALID]
    assert records[1].job_id == f"{file}[limits.velocity=-1.0]"
    assert records[1].message.startswith(f"{file}: sweep (limits.velocity): expected a positive number [rad/s]")
    with pytest.raises(InvalidJob, match=r"sweep\.limit\.velocity: 'limit' is not a job key; did you mean 'limits'\?"):
        expand(planar_job(sweep={"limit.velocity": [1.0]}))
    with pytest.raises(InvalidJob, match=r"sweep\.grid: expected a non-empty list of values"):
        expand(planar_job(sweep={"grid": 100}))
    with pytest.raises(InvalidJob, match=r"sweep\.path\.waypoints_file: no file matches 'none/\*\.csv'"):
        expand(planar_job(sweep={"path.waypoints_file": "none/*.csv"}), base_dir=tmp_path)
    with pytest.raises(InvalidJob, match=r"pathpacer batch"):          # a sweep is not one job
        pp.Job.load(file)


# ------------------------------------------------------------------------------------------- plan_many

def test_plan_many_on_a_local_pool_plans_what_plan_plans_and_reports_failures_as_records(tmp_path):
    velocities = [1.0, 1.5, 2.0, 2.5, 3.0]
    jobs = [pp.Job.from_dict(planar_job(limits={"velocity": v})) for v in velocities]
    jobs.insert(2, pp.Job.from_dict(planar_job(limits={"torque": 1.0})))          # below gravity: infeasible
    missing = write_job(tmp_path, "missing.yaml", planar_job(path={"waypoints_file": "missing.csv"}))
    with local_pool(2) as pool:
        records = plan_many(jobs + [missing], pool, chunk=2)
    assert [r.status for r in records] == [JobStatus.OK] * 2 + [JobStatus.INFEASIBLE] + [JobStatus.OK] * 3 + \
        [JobStatus.INVALID]
    assert [r.job_id for r in records[:-1]] == [f"job-{i}" for i in range(1, 7)]
    planned = [r for r in records if r.ok]
    for record, velocity in zip(planned, velocities):
        direct = pp.Job.from_dict(planar_job(limits={"velocity": velocity})).plan()
        assert record.duration_s == pytest.approx(direct.duration_s, rel=1e-12)
        assert record.worst_ratio == pytest.approx(direct.report.worst.ratio, rel=1e-9)
        assert record.utilisation.keys() == direct.report.utilisation().keys()
    assert all(not r.worker.endswith(f":{os.getpid()}") for r in planned)     # the pool's processes planned
    assert records[2].worst_limit == "torque" and records[2].worst_joint == 1 and "torque" in records[2].message
    assert "missing.csv" in records[-1].message and records[-1].exit_code == 2


def test_a_process_of_the_local_pool_killed_during_a_batch_loses_no_job(tmp_path):
    jobs = [(f"v{i}", pp.Job.from_dict(planar_job(limits={"velocity": 1.0 + 0.1 * i},
                                                  output={"rate_hz": 100, "trajectory": "t.csv"})))
            for i in range(16)]
    killed = []

    def kill_the_first_worker(record):
        if not killed:
            killed.append(record.worker)
            os.kill(int(record.worker.rsplit(":", 1)[1]), signal.SIGKILL)

    records = plan_many(jobs, workers=2, chunk=2, out_dir=tmp_path, on_record=kill_the_first_worker)
    assert killed and [r.job_id for r in records] == [job_id for job_id, _ in jobs]
    assert all(r.ok and Path(r.outputs[0]).is_file() for r in records), [r.message for r in records if not r.ok]
    assert {r.worker for r in records} - set(killed)               # a new pool took over the lost tasks
    direct = pp.Job.from_dict(planar_job(limits={"velocity": 1.5})).plan()
    assert records[5].duration_s == pytest.approx(direct.duration_s, rel=1e-12)


def test_jobs_are_bundled_into_tasks_of_the_target_work_or_of_the_given_chunk(monkeypatch):
    jobs = [pp.Job.from_dict(planar_job(grid=10, limits={"velocity": 1.0 + 0.01 * i})) for i in range(20)]
    monkeypatch.setattr("pathpacer.batch.TASK_TARGET_S", 1e3)    # far above 20 jobs' work: the even shares
    executor = CountingExecutor()
    records = plan_many(jobs, executor)
    assert all(r.ok for r in records)
    # nothing measured yet: one job each; then half of what is left (two tasks in flight on one worker)
    assert executor.task_sizes == [1, 1, 9, 5, 2, 1, 1]
    monkeypatch.setattr("pathpacer.batch.TASK_TARGET_S", 1e-6)   # far below one job's work: a job per task
    monkeypatch.setattr("pathpacer.batch.OVERHEAD_SHARE", float("inf"))
    executor = CountingExecutor()
    plan_many(jobs[:5], executor)
    assert executor.task_sizes == [1] * 5
    executor = CountingExecutor()
    plan_many(jobs[:10], executor, chunk=4)
    assert executor.task_sizes == [4, 4, 2]


class SlowExecutor(CountingExecutor):
    """Takes 50 ms to hand over each task, as a busy scheduler might."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        time.sleep(0.05)
        return super().submit(fn, *args, **kwargs)


def test_an_executor_with_a_large_overhead_per_task_gets_larger_tasks():
    jobs = [pp.Job.from_dict(planar_job(grid=10, limits={"velocity": 1.0 + 0.01 * i})) for i in range(20)]
    executor = SlowExecutor()
    assert all(r.ok for r in plan_many(jobs, executor))
    # 50 ms of overhead a task: tasks of 0.5 s of planning (OVERHEAD_SHARE 0.1), far more than 10 ms
    assert executor.task_sizes[:2] == [1, 1] and executor.task_sizes[2] >= 3 and len(executor.task_sizes) <= 8


# ------------------------------------------------------------------------------------------- resume

def test_a_rerun_skips_finished_jobs_and_plans_again_only_what_is_incomplete(tmp_path):
    file = write_job(tmp_path, "sweep.yaml", planar_job(output={"rate_hz": 100, "trajectory": ["t.csv", "t.npz"]},
                                                        sweep={"limits.velocity": [1.0, 2.0, 3.0]}))
    out = tmp_path / "out"
    first = plan_many([file], SerialExecutor(), out_dir=out)
    assert all(r.ok and not r.reused and len(r.outputs) == 2 for r in first)
    folders = {Path(r.outputs[0]).parent for r in first}
    assert folders == {out / r.key for r in first} and len(folders) == 3
    stamps = {f: f.stat().st_mtime_ns for folder in folders for f in folder.iterdir()}
    samples = pp.SampledTrajectory.load(first[0].outputs[0])
    assert samples.t[-1] == pytest.approx(first[0].duration_s)
    replay = pp.Job.load(out / first[0].key / "job.yaml")               # the folder replays its job
    assert replay.output.trajectory == (out / first[0].key / "t.csv", out / first[0].key / "t.npz")

    again = CountingExecutor()
    second = plan_many([file], again, out_dir=out)
    assert again.task_sizes == [] and all(r.reused for r in second)
    assert [(r.job_id, r.key, r.duration_s, r.outputs) for r in second] == \
        [(r.job_id, r.key, r.duration_s, r.outputs) for r in first]
    assert {f: f.stat().st_mtime_ns for f in stamps} == stamps

    broken = Path(first[1].outputs[1])
    size = broken.stat().st_size
    broken.write_bytes(broken.read_bytes()[:100])                      # as if cut off
    (out / ".partial-left-by-a-crash").mkdir()
    third_executor = CountingExecutor()
    third = plan_many([file], third_executor, out_dir=out)
    assert third_executor.task_sizes == [1] and [r.reused for r in third] == [True, False, True]
    assert broken.stat().st_size == size and pp.SampledTrajectory.load(broken).t[-1] == first[1].duration_s

    forced = CountingExecutor()
    plan_many([file], forced, out_dir=out, force=True)
    assert sum(forced.task_sizes) == 3

    write_waypoints(tmp_path / "w.csv", WAYPOINTS)
    data = planar_job(path={"waypoints_file": "w.csv"})
    record = plan_many([write_job(tmp_path, "w.yaml", data)], SerialExecutor(), out_dir=out)[0]
    write_waypoints(tmp_path / "w.csv", [[0.2, -0.5], [0.9, 0.3], [1.4, 0.9]])   # same file name, other path
    changed = plan_many([tmp_path / "w.yaml"], SerialExecutor(), out_dir=out)[0]
    assert changed.key != record.key and not changed.reused and changed.duration_s != record.duration_s


def test_identical_jobs_in_one_batch_are_planned_once(tmp_path):
    job = pp.Job.from_dict(planar_job())
    executor = CountingExecutor()
    records = plan_many([("a", job), ("b", job), ("c", job.replace(grid=40))], executor, out_dir=tmp_path)
    assert sum(executor.task_sizes) == 2 and [r.reused for r in records] == [False, True, False]
    assert records[0].key == records[1].key != records[2].key and records[0].duration_s == records[1].duration_s


# ------------------------------------------------------------------------------------------- the command

def test_batch_command_plans_the_sweep_locally_writes_the_table_and_skips_it_on_a_rerun(tmp_path, capsys,
                                                                                        monkeypatch):
    monkeypatch.chdir(REPOSITORY)
    results = tmp_path / "out.csv"
    code, out, _ = run(capsys, "batch", "examples/sweep.yaml", "--results", results, "--out-dir",
                       tmp_path / "batch", "--workers", 2)
    assert code == 0 and "6 jobs: 6 planned (6 now, 0 already in" in out
    rows = read_table(results)
    assert [row["job_id"] for row in rows] == [f"examples/sweep.yaml{v.suffix}"
                                               for v in expand(yaml.safe_load(SWEEP_EXAMPLE.read_text()))]
    assert all(row["status"] == "ok" and row["exit_code"] == "0" and Path(row["outputs"]).is_file() for row in rows)
    durations = [float(row["duration_s"]) for row in rows]
    assert durations[0] > durations[2] > durations[4]              # more torque, faster
    code, out, _ = run(capsys, "batch", "examples/sweep.yaml", "--results", results, "--out-dir", tmp_path / "batch")
    assert code == 0 and "6 planned (0 now, 6 already in" in out
    assert [float(row["duration_s"]) for row in read_table(results)] == durations


def test_batch_command_exits_with_the_worst_code_and_lists_the_failures(tmp_path, capsys):
    good = write_job(tmp_path, "good.yaml", planar_job())
    infeasible = write_job(tmp_path, "infeasible.yaml", planar_job(limits={"torque": 1.0}))
    invalid = write_job(tmp_path, "invalid.yaml", planar_job(grid=1))
    code, out, err = run(capsys, "batch", invalid, good, infeasible, "--workers", 1, "--out-dir", tmp_path / "o")
    assert code == 3
    assert f"error: {invalid}: invalid: {invalid}: grid: expected" in err
    assert f"error: {infeasible}: infeasible: " in err and "3 jobs: 1 planned" in out and "2 failed" in out
    rows = read_table(tmp_path / "o" / "results.csv")
    assert [row["status"] for row in rows] == ["invalid", "ok", "infeasible"]
    code, _, err = run(capsys, "batch", tmp_path / "nothing-here", "--workers", 1, "--out-dir", tmp_path / "o")
    assert code == 2 and "does not exist" in err


def test_parquet_needs_pyarrow_and_dask_needs_the_cluster_extra(tmp_path, capsys, monkeypatch):
    records = plan_many([pp.Job.from_dict(planar_job())], SerialExecutor())
    try:
        import pyarrow.parquet
    except ImportError:
        with pytest.raises(MissingDependency, match=r"pip install pyarrow"):
            write_table(records, tmp_path / "results.parquet")
    else:
        table = pyarrow.parquet.read_table(write_table(records, tmp_path / "results.parquet")).to_pylist()
        assert table[0]["duration_s"] == records[0].duration_s and table[0]["status"] == "ok"
    monkeypatch.setitem(sys.modules, "distributed", None)           # as if not installed
    code, _, err = run(capsys, "batch", SWEEP_EXAMPLE, "--scheduler", "tcp://127.0.0.1:1", "--out-dir", tmp_path)
    assert code == 2 and "pip install 'pathpacer[cluster]'" in err


# ------------------------------------------------------------------------------------------- Dask

@pytest.fixture(scope="module")
def dask_client():
    """A LocalCluster of two worker processes (one thread each) on localhost, with pathpacer imported."""
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0",
                                  host="127.0.0.1") as cluster, distributed.Client(cluster) as client:
        client.run(lambda: __import__("pathpacer.batch"))
        yield client


def test_plan_many_on_a_dask_cluster_plans_what_the_local_run_plans(dask_client, tmp_path):
    local = plan_many([SWEEP_EXAMPLE], SerialExecutor())
    records = plan_many([SWEEP_EXAMPLE], dask_client, out_dir=tmp_path)
    assert [r.job_id for r in records] == [r.job_id for r in local] and all(r.ok for r in records)
    assert [r.duration_s for r in records] == pytest.approx([r.duration_s for r in local], rel=1e-12)
    pids = set(dask_client.run(os.getpid).values())
    assert {int(r.worker.rsplit(":", 1)[1]) for r in records} <= pids
    assert all(Path(r.outputs[0]).is_file() for r in records)


def test_a_worker_killed_during_a_batch_loses_no_job(dask_client, tmp_path):
    jobs = [(f"torque-{share}", pp.Job.from_dict({"robot": "racer3", "path": {"paper": "A"}, "grid": 100,
                                                  "limits": {"torque": f"{share}%"},
                                                  "output": {"rate_hz": 100, "trajectory": "t.csv"}}))
            for share in range(70, 94)]
    killed = {}

    def kill_a_busy_worker(record):
        busy = [address for address, keys in dask_client.processing().items() if keys]
        if killed or not busy:
            return
        pid = dask_client.run(os.getpid, workers=busy[:1])[busy[0]]
        os.kill(pid, signal.SIGKILL)
        killed.update(address=busy[0], pid=pid)

    records = plan_many(jobs, dask_client, chunk=3, out_dir=tmp_path, on_record=kill_a_busy_worker)
    assert killed, "no worker was killed"
    assert [r.job_id for r in records] == [job_id for job_id, _ in jobs]
    assert all(r.ok for r in records), [r.message for r in records if not r.ok]
    assert len({r.key for r in records}) == len(jobs) and all(Path(r.outputs[0]).is_file() for r in records)
    assert killed["address"] not in dask_client.nthreads()          # it died; its tasks ran elsewhere
    write_table(records, tmp_path / "results.csv")
    assert sorted(row["job_id"] for row in read_table(tmp_path / "results.csv")) == sorted(j for j, _ in jobs)


def _free_port() -> int:
    with socket.socket() as probe:
        probe.bind(("127.0.0.1", 0))
        return probe.getsockname()[1]


def test_batch_command_on_a_separately_started_dask_scheduler(tmp_path, capsys, monkeypatch):
    dask = Path(sys.executable).with_name("dask")
    address = f"tcp://127.0.0.1:{_free_port()}"
    started = [subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", address.rsplit(":", 1)[1],
                                 "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)]
    try:
        started.append(subprocess.Popen([str(dask), "worker", address, "--nworkers", "2", "--nthreads", "1",
                                         "--no-dashboard"], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
        with distributed.Client(address, timeout=30) as client:
            client.wait_for_workers(2, timeout=60)
        monkeypatch.chdir(REPOSITORY)
        code, out, _ = run(capsys, "batch", "examples/sweep.yaml", "--results", tmp_path / "out.csv", "--out-dir",
                           tmp_path / "batch", "--scheduler", address)
        assert code == 0 and f"the Dask scheduler at {address}: 2 workers" in out and "6 now" in out
        rows = read_table(tmp_path / "out.csv")
        local = plan_many([SWEEP_EXAMPLE], SerialExecutor())
        assert [float(row["duration_s"]) for row in rows] == pytest.approx([r.duration_s for r in local], rel=1e-12)
        monkeypatch.setenv("DASK_SCHEDULER_ADDRESS", address)
        code, out, _ = run(capsys, "batch", "examples/sweep.yaml", "--out-dir", tmp_path / "batch")
        assert code == 0 and f"the Dask scheduler at {address}" in out and "0 now, 6 already" in out
    finally:
        for process in reversed(started):
            process.send_signal(signal.SIGTERM)
        for process in reversed(started):
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                process.kill()
                process.wait()


def test_an_unreachable_scheduler_is_a_clear_error():
    from pathpacer.cluster import connect
    with pytest.raises(pp.InvalidInput, match=r"no Dask scheduler answered there within 1 s.*dask scheduler"):
        connect(f"tcp://127.0.0.1:{_free_port()}", timeout_s=1.0)


def test_a_frame_limit_that_binds_is_the_worst_limit_without_a_joint():
    """worst_joint names a joint only for a joint limit: a frame's limit binds with its frame in its name."""
    jobs = [pp.Job.from_dict(planar_job(limits={"tool": {"linear_speed": 0.05}})),
            pp.Job.from_dict(planar_job(limits={"velocity": 0.5}))]
    tool, joint = plan_many(jobs, SerialExecutor())
    assert tool.ok and tool.worst_limit == "linear speed of frame 'ee_link'" and tool.worst_joint is None
    assert tool.worst_ratio == pytest.approx(1.0, abs=1e-3)
    assert joint.worst_limit == "velocity" and isinstance(joint.worst_joint, int)
