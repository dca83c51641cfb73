"""Many plans at once: ``plan_many`` runs jobs on any ``concurrent.futures.Executor``.

    records = pp.plan_many(["examples/sweep.yaml"])                      # a local process pool
    records = pp.plan_many(jobs, client.get_executor())                  # a Dask cluster (or pass the Client)

Jobs are bundled into tasks of at least ``TASK_TARGET_S`` of planning each, and more where the executor's
overhead per task is large (sized from the wall times of the jobs done so far and the time the workers spent
otherwise), at most ``TASKS_PER_WORKER`` tasks per worker in flight; the executor does the scheduling
(Dask reschedules the tasks of a worker that dies, and retries a task that raises). One ``JobRecord`` per job
comes back, in the order of the input; a job's failure is its record's status, never an exception.

With ``out_dir``, every job's outputs are written into ``out_dir/<content hash>/`` in one step
(``batch_store``) by the calling process (workers only plan and send the files' bytes back), and a job whose
folder is there and complete is not planned again (``force=True`` plans it anyway). docs/batch.md shows it all.
"""

from __future__ import annotations

import csv
import math
import multiprocessing
import os
import socket
import statistics
import tempfile
import time
from collections import deque
from concurrent.futures import FIRST_COMPLETED, BrokenExecutor, Executor, Future, ProcessPoolExecutor, wait
from contextlib import nullcontext
from dataclasses import dataclass, field, fields, replace
from enum import Enum
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from .batch_store import JobStore, job_key
from .errors import Infeasible, InvalidInput, MissingDependency, PathpacerError, SolverFailed, VerificationFailed
from .job import JOB_FORMATS, Job, read_job_file
from .limits import JointBounds
from .progress import Progress
from .sweep import expand

#: the least planning a task carries [s]
TASK_TARGET_S = 0.01
#: the largest share of a task's time its overheads may take (sending, scheduling, results; 0.2 ms a task for
#: a local pool, 3-6 ms for Dask on a busy 2-core machine, docs/batch.md): tasks grow until they do ...
OVERHEAD_SHARE = 0.1
#: ... but not beyond this [s], so that the batch stays balanced and a lost task costs little
MAX_TASK_S = 1.0
#: tasks in flight per worker thread: one running and one waiting, so that no worker idles between tasks
TASKS_PER_WORKER = 2
#: how many of the latest jobs' wall times size the next task
TIMING_WINDOW = 50
#: how often a task that raised (not a job that failed: that is a record) is tried again on a Dask cluster; a
#: task whose worker died is rescheduled by Dask itself (distributed.scheduler.allowed-failures times)
TASK_RETRIES = 2
TABLE_FORMATS = (".csv", ".parquet")


class JobStatus(str, Enum):
    """How a job ended. ``error``: not the job's own failure (its task was lost, or a pathpacer bug)."""

    OK = "ok"
    INVALID = "invalid"
    INFEASIBLE = "infeasible"
    SOLVER_FAILED = "solver_failed"
    CHECK_FAILED = "check_failed"
    ERROR = "error"

    @property
    def exit_code(self) -> int:
        """The exit code of ``pathpacer plan`` for this outcome: 0, 2 invalid, 3 infeasible, 4 otherwise."""
        return {"ok": 0, "invalid": 2, "infeasible": 3}.get(self.value, 4)


#: outcomes that belong to the job (every run ends the same way): stored, and not planned again by a re-run
STORED = (JobStatus.OK, JobStatus.INFEASIBLE, JobStatus.SOLVER_FAILED, JobStatus.CHECK_FAILED)
_NAN = float("nan")


@dataclass(frozen=True)
class JobRecord:
    """One job of a batch. ``duration_s`` of the motion and ``plan_time_s`` of ``plan`` (NaN unless planned),
    ``wall_time_s`` of the whole job on its worker (loading, planning, sampling, export); the most utilised
    limit (``worst_limit``, 1-based ``worst_joint``, ``worst_ratio`` = |value|/limit; for an infeasible job
    the limit and joint that fail); ``utilisation`` the largest ratio of each limit; ``outputs`` the files
    written; ``message`` the error; ``key`` the content hash; ``reused``: taken from an earlier run (or from
    an identical job of the same batch); ``worker`` host:pid that planned it."""

    job_id: str
    status: JobStatus
    duration_s: float = _NAN
    plan_time_s: float = _NAN
    wall_time_s: float = _NAN
    worst_limit: str = ""
    worst_joint: int | None = None
    worst_ratio: float = _NAN
    utilisation: Mapping[str, float] = field(default_factory=dict)
    outputs: tuple[str, ...] = ()
    message: str = ""
    notes: tuple[str, ...] = ()
    key: str = ""
    source: str = ""
    reused: bool = False
    worker: str = ""

    @property
    def ok(self) -> bool:
        return self.status is JobStatus.OK

    @property
    def exit_code(self) -> int:
        return self.status.exit_code

    def to_dict(self) -> dict[str, Any]:
        """Plain values (the status as its name), for JSON and ``from_dict``."""
        out = {f.name: getattr(self, f.name) for f in fields(self)}
        out.update(status=self.status.value, utilisation=dict(self.utilisation), outputs=list(self.outputs),
                   notes=list(self.notes))
        return out

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> "JobRecord":
        known = {f.name for f in fields(cls)}
        values = {name: value for name, value in data.items() if name in known}
        values.update(status=JobStatus(data["status"]), outputs=tuple(data.get("outputs", ())),
                      notes=tuple(data.get("notes", ())), utilisation=dict(data.get("utilisation", {})))
        return cls(**values)

    def row(self, limits: Iterable[str] = ()) -> dict[str, Any]:
        """One line of the results table: scalars only, a column ``<limit>_utilisation`` per limit."""
        row = {"job_id": self.job_id, "status": self.status.value, "exit_code": self.exit_code}
        for name in ("duration_s", "plan_time_s", "wall_time_s", "worst_limit", "worst_joint", "worst_ratio"):
            row[name] = getattr(self, name)
        for limit in limits:
            row[f"{limit}_utilisation"] = self.utilisation.get(limit, _NAN)
        row.update(outputs=";".join(self.outputs), reused=self.reused, message=self.message,
                   notes=" | ".join(self.notes), key=self.key, source=self.source, worker=self.worker)
        return row


class SerialExecutor(Executor):
    """Runs each task at once in the calling process (``pathpacer batch --workers 1``, debugging)."""

    def submit(self, fn, /, *args, **kwargs) -> Future:
        future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except Exception as err:
            future.set_exception(err)
        return future


def machine_workers() -> int:
    """The cores this process may use."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:       # not on Linux
        return os.cpu_count() or 1


def local_pool(workers: int | None = None) -> ProcessPoolExecutor:
    """A process pool of ``workers`` processes (default: one per core). Where there is a fork server (Linux,
    macOS) its processes are forked from one that has imported pathpacer once, and inherit no threads."""
    methods = multiprocessing.get_all_start_methods()
    context = multiprocessing.get_context("forkserver" if "forkserver" in methods else "spawn")
    if "forkserver" in methods:
        context.set_forkserver_preload(["pathpacer.batch"])
    return ProcessPoolExecutor(max_workers=workers or machine_workers(), mp_context=context)


# ------------------------------------------------------------------------------------------- the jobs

def load_jobs(*sources) -> list[tuple[str, Job]]:
    """``(job_id, Job)`` of job files, folders of them (every .yaml, .yml, .json directly inside) and sweeps,
    in order; the first invalid one raises its ``InvalidInput``."""
    out = []
    for job_id, job, _ in _expanded(sources):
        if isinstance(job, Exception):
            raise job
        out.append((job_id, job))
    return out


def _expanded(sources) -> list[tuple[str, Job | InvalidInput, str]]:
    """Each source as (job id, Job or the InvalidInput that stops it, job file); sources are files, folders,
    Jobs or (id, Job) pairs."""
    out: list[tuple[str, Job | InvalidInput, str]] = []
    for number, source in enumerate(sources, start=1):
        if isinstance(source, Job):
            file = str(source.source) if source.source is not None else ""
            out.append((file or f"job-{number}", source, file))
        elif isinstance(source, tuple) and len(source) == 2 and isinstance(source[1], Job):
            out.append((str(source[0]), source[1], str(source[1].source or "")))
        elif isinstance(source, (str, os.PathLike)):
            path = Path(source)
            if path.is_dir():
                files = sorted(f for f in path.iterdir() if f.suffix.lower() in JOB_FORMATS and f.is_file())
                if not files:
                    out.append((str(path), InvalidInput(f"{path}: no job files ({', '.join(JOB_FORMATS)}) in this "
                                                        f"folder."), str(path)))
                for file in files:
                    out.extend(_file_jobs(file))
            else:
                out.extend(_file_jobs(path))
        else:
            out.append((f"job-{number}", InvalidInput(f"job {number}: expected a job file, a folder of job files, "
                                                      f"a Job or a (job id, Job) pair, got a "
                                                      f"{type(source).__name__}."), ""))
    return out


def _file_jobs(file: Path) -> list[tuple[str, Job | InvalidInput, str]]:
    label = str(file)
    if not file.is_file():
        problem = "is not a job file" if file.exists() else "does not exist"
        return [(label, InvalidInput(f"job file {label!r} {problem}."), label)]
    base = file.resolve().parent
    try:
        variants = expand(read_job_file(file), base_dir=base, file=file)
    except InvalidInput as err:
        return [(label, err, label)]
    out = []
    for variant in variants:
        try:
            job: Job | InvalidInput = Job.from_dict(variant.data, base_dir=base, source=file,
                                                    flag_names={key: "sweep" for key in variant.keys})
        except InvalidInput as err:
            job = err
        out.append((label + variant.suffix, job, label))
    return out


def _output_clash(job: Job) -> str:
    names = [f.name for f in job.output.trajectory] + ([job.output.plot.name] if job.output.plot else [])
    clashes = sorted({name for name in names if names.count(name) > 1} | {"record.json", "job.yaml"} & set(names))
    if not clashes:
        return ""
    return (f"{job.naming('output')}: a batch writes every output of a job into one folder, so their file names "
            f"must differ and not be record.json or job.yaml: {', '.join(clashes)}; rename them.")


# ------------------------------------------------------------------------------------------- planning

def plan_many(jobs, executor=None, *, chunk: int | None = None,
              progress: bool | Callable[[int], Progress] = True, out_dir=None, force: bool = False,
              on_record: Callable[[JobRecord], None] | None = None, workers: int | None = None) -> list[JobRecord]:
    """Plan many jobs; one ``JobRecord`` per job, in the order of ``jobs``. Never raises for a job's failure.

    jobs: job files, folders of job files, ``Job``s or ``(job_id, Job)`` pairs; a job file with a ``sweep``
    stands for all its jobs (pathpacer.sweep). executor: any ``concurrent.futures.Executor``, a Dask
    ``Client`` (its executor is used, with ``TASK_RETRIES``), or None for a local process pool of ``workers``
    processes (default: one per core; if one of them dies, the pool is replaced and the jobs of its lost tasks
    go again). chunk: jobs per task (default: enough for ``TASK_TARGET_S`` of work each). progress: a bar on
    stderr when it is a terminal, or a function of the number of jobs that gives the ``Progress`` to advance.
    out_dir: a folder for the outputs (``out_dir/<key>/``: the trajectory files and plot the job names,
    job.yaml, record.json); without it nothing is written. force: plan jobs whose complete outputs are
    already in ``out_dir``. on_record: called with each record as it arrives (in the order of completion).
    """
    for name, value in (("chunk", chunk), ("workers", workers)):
        if value is not None and (isinstance(value, bool) or not isinstance(value, int) or value < 1):
            raise InvalidInput(f"{name}: expected a whole number ≥ 1, got {value!r}.")
    entries = _expanded([jobs] if isinstance(jobs, (str, os.PathLike, Job)) else jobs)
    store = JobStore(out_dir) if out_dir is not None else None
    records: list[JobRecord | None] = [None] * len(entries)
    groups: dict[str, list[int]] = {}          # content hash -> entries that are that job
    bar = progress(len(entries)) if callable(progress) else Progress(len(entries), "planning",
                                                                     enabled=None if progress else False)

    def finish(index: int, record: JobRecord):
        records[index] = record
        bar.advance(record.job_id)
        if on_record is not None:
            on_record(record)

    with bar:
        for index, (job_id, job, source) in enumerate(entries):
            if isinstance(job, Exception) or _output_clash(job):
                message = str(job) if isinstance(job, Exception) else _output_clash(job)
                finish(index, JobRecord(job_id, JobStatus.INVALID, message=message, source=source))
                continue
            key = job_key(job)
            stored = store.load(key) if store is not None and not force else None
            if stored is not None and JobStatus(stored["status"]) in STORED:
                finish(index, replace(JobRecord.from_dict(stored), job_id=job_id, source=source, reused=True))
            else:
                groups.setdefault(key, []).append(index)
        if not groups:
            return list(records)
        own = executor is None
        executors = [local_pool(workers) if own else _as_executor(executor)]
        try:
            first = [(key, entries[indices[0]][1]) for key, indices in groups.items()]
            renew = (lambda: local_pool(workers)) if own else None
            for (key, job), record, files in _run(executors, renew, first, chunk, write=store is not None):
                outputs: tuple[str, ...] = ()
                if store is not None and record.status in STORED:
                    outputs = tuple(str(f) for f in store.save(key, replace(record, job_id="").to_dict(), files,
                                                               job))
                for n, index in enumerate(groups[key]):
                    job_id, _, source = entries[index]
                    finish(index, replace(record, job_id=job_id, source=source, key=key, outputs=outputs,
                                          reused=n > 0))
        finally:
            if own:
                for pool in executors:
                    pool.shutdown(wait=True, cancel_futures=True)
    return list(records)


def _as_executor(executor) -> Executor:
    if hasattr(executor, "get_executor") and not isinstance(executor, Executor):   # a distributed.Client
        return executor.get_executor(pure=False, retries=TASK_RETRIES)
    if not isinstance(executor, Executor):
        raise InvalidInput(f"executor: expected a concurrent.futures.Executor or a Dask Client, got a "
                           f"{type(executor).__name__}.")
    return executor


def _run(executors: list[Executor], renew: Callable[[], Executor] | None, jobs: list[tuple[str, Job]],
         chunk: int | None, write: bool):
    """Yield ``((key, job), record, files)`` as tasks complete, keeping ``TASKS_PER_WORKER`` tasks per worker
    in flight, each of ``chunk`` jobs or sized from the latest jobs' wall times.

    ``executors[-1]`` is the one in use. A local pool breaks when one of its processes dies (killed, out of
    memory, a crash in native code): ``renew()`` then gives a new one (appended to ``executors``) and the jobs
    of the lost tasks go again, one per task, each at most TASK_RETRIES more times."""
    queue = deque((item, 0) for item in jobs)          # (job, failed attempts)
    running: dict[Future, tuple[Executor, list]] = {}
    wall_times: deque[float] = deque(maxlen=TIMING_WINDOW)
    workers = _worker_count(executors[-1])
    clock = _Clock()
    try:
        while queue or running:
            executor, capacity = executors[-1], workers()
            while queue and len(running) < TASKS_PER_WORKER * capacity:
                size = 1 if queue[0][1] else chunk or _task_size(wall_times, len(queue), capacity,
                                                                 clock.overhead(capacity))
                bundle = [queue.popleft()]
                while len(bundle) < size and queue and not queue[0][1]:
                    bundle.append(queue.popleft())
                try:
                    future = executor.submit(_plan_bundle, [job for (_, job), _ in bundle], write)
                except BrokenExecutor as err:    # broken by a task that ended just now: handled below
                    future = Future()
                    future.set_exception(err)
                running[future] = (executor, bundle)
            done, _ = wait(list(running), return_when=FIRST_COMPLETED)
            for future in done:
                used, bundle = running.pop(future)
                try:
                    outcomes = future.result()
                except BrokenExecutor as err:
                    if renew is None:
                        outcomes = [_lost(err, job) for (_, job), _ in bundle]
                    else:
                        if used is executors[-1]:
                            used.shutdown(wait=False, cancel_futures=True)
                            executors.append(renew())
                            workers = _worker_count(executors[-1])
                        for item, attempts in bundle:
                            if attempts < TASK_RETRIES:
                                queue.appendleft((item, attempts + 1))
                            else:
                                yield (item, *_lost(err, item[1], attempts + 1))
                        continue
                except Exception as err:      # the task itself failed: a worker lost beyond Dask's retries, ...
                    outcomes = [_lost(err, job) for (_, job), _ in bundle]
                clock.task_done(sum(record.wall_time_s for record, _ in outcomes
                                    if record.status is not JobStatus.ERROR))
                for (item, _), (record, files) in zip(bundle, outcomes):
                    if record.status is not JobStatus.ERROR:
                        wall_times.append(record.wall_time_s)
                    yield item, record, files
    finally:
        for future in running:
            future.cancel()


def _task_size(wall_times, remaining: int, workers: int, overhead_s: float) -> int:
    """Jobs for the next task: enough work for TASK_TARGET_S, and for ``overhead_s`` a task to be at most
    OVERHEAD_SHARE of it (up to MAX_TASK_S); at most an even share of what is left among the tasks in flight."""
    if not wall_times:
        return 1
    per_job = max(statistics.median(wall_times), 1e-6)
    target = max(TASK_TARGET_S, min(overhead_s / OVERHEAD_SHARE, MAX_TASK_S))
    return max(1, min(math.ceil(target / per_job), math.ceil(remaining / (TASKS_PER_WORKER * workers))))


class _Clock:
    """The overhead of a task as the batch has gone so far: the workers' time not spent planning (elapsed
    time × workers − the jobs' wall times), per completed task. Early on it also counts the work of the tasks
    still running; that share falls as tasks complete."""

    def __init__(self):
        self.started = time.perf_counter()
        self.work_s = 0.0
        self.tasks = 0

    def task_done(self, work_s: float):
        self.work_s += work_s
        self.tasks += 1

    def overhead(self, workers: int) -> float:
        if not self.tasks:
            return 0.0
        return max(0.0, (time.perf_counter() - self.started) * workers - self.work_s) / self.tasks


def _worker_count(executor: Executor) -> Callable[[], int]:
    """How many tasks the executor runs at once, asked again at most once a second (a cluster may grow)."""
    client = getattr(executor, "_client", None)            # distributed's ClientExecutor
    if client is None or not hasattr(client, "nthreads"):
        count = getattr(executor, "_max_workers", None) or (1 if isinstance(executor, SerialExecutor)
                                                             else machine_workers())
        return lambda: count
    asked = {"at": -math.inf, "count": 1}

    def count() -> int:
        if time.monotonic() - asked["at"] > 1.0:
            asked.update(at=time.monotonic(), count=max(1, sum(client.nthreads().values())))
        return asked["count"]
    return count


def _lost(err: Exception, job: Job, attempts: int = 1) -> tuple[JobRecord, dict]:
    tries = f" in each of its {attempts} attempts" if attempts > 1 else ""
    return JobRecord("", JobStatus.ERROR, source=str(job.source or ""),
                     message=f"the task planning this job failed{tries} ({type(err).__name__}: {err}); run the "
                             f"batch again to plan it, or plan the job alone with `pathpacer plan` to see why"), {}


# ------------------------------------------------------------------------------------------- on a worker

def _plan_bundle(jobs: list[Job], write: bool) -> list[tuple[JobRecord, dict[str, bytes]]]:
    """A task: plan each job; a record and the bytes of its output files (by name) for each."""
    return [plan_record(job, write) for job in jobs]


def plan_record(job: Job, write: bool = False) -> tuple[JobRecord, dict[str, bytes]]:
    """Plan one job: its record (no job id, key or outputs yet) and, with ``write``, the bytes of the files the
    job names (by file name), written in a temporary folder. Never raises for the job's own failure."""
    started = time.perf_counter()
    notes: list[str] = []
    base = {"source": str(job.source or ""), "worker": f"{socket.gethostname()}:{os.getpid()}"}
    with tempfile.TemporaryDirectory(prefix="pathpacer-job-") if write else nullcontext() as folder:
        local = _written_into(job, Path(folder) if folder else None)
        try:
            result = local.plan(warn=notes.append)
            files = {file.name: file.read_bytes() for file in local.write_outputs(result)} if folder else {}
        except PathpacerError as err:
            return JobRecord("", _status(err), wall_time_s=time.perf_counter() - started, message=str(err),
                             notes=tuple(notes), worst_limit=getattr(err, "limit", None) or "",
                             worst_joint=getattr(err, "joint", None), **base), {}
        except Exception as err:   # a bug of ours, not the job's: said so, and the batch goes on
            return JobRecord("", JobStatus.ERROR, wall_time_s=time.perf_counter() - started,
                             message=f"internal error ({type(err).__name__}: {err}); this is a pathpacer bug: please "
                                     f"report it with the job file", notes=tuple(notes), **base), {}
    worst = result.report.worst
    per_joint = worst is not None and isinstance(result.limits.get(worst.limit), JointBounds)  # not a frame's
    return JobRecord("", JobStatus.OK, duration_s=result.duration_s, plan_time_s=result.total_time_s,
                     wall_time_s=time.perf_counter() - started, worst_limit=worst.limit if worst else "",
                     worst_joint=worst.joint if per_joint else None, worst_ratio=worst.ratio if worst else _NAN,
                     utilisation={name: check.ratio for name, check in result.report.utilisation().items()},
                     notes=tuple(notes) + tuple(result.notes), **base), files


def _written_into(job: Job, folder: Path | None) -> Job:
    """The job with its outputs in ``folder`` (same file names), or with none."""
    if folder is None:
        return replace(job, output=replace(job.output, trajectory=(), plot=None))
    return replace(job, output=replace(job.output, trajectory=tuple(folder / f.name for f in job.output.trajectory),
                                       plot=folder / job.output.plot.name if job.output.plot is not None else None))


def _status(err: PathpacerError) -> JobStatus:
    if isinstance(err, Infeasible):
        return JobStatus.INFEASIBLE
    if isinstance(err, VerificationFailed):
        return JobStatus.CHECK_FAILED
    if isinstance(err, SolverFailed):
        return JobStatus.SOLVER_FAILED
    return JobStatus.INVALID if isinstance(err, InvalidInput) else JobStatus.ERROR


# ------------------------------------------------------------------------------------------- the table

def check_table_file(file) -> Path:
    """Fail before planning if the results table cannot be written: its format (.csv, or .parquet with
    pyarrow) and its folder."""
    file = Path(file)
    if file.suffix.lower() not in TABLE_FORMATS:
        raise InvalidInput(f"--results {str(file)!r}: unknown extension {file.suffix!r}; use .csv, or .parquet "
                           f"(with pyarrow).")
    if file.suffix.lower() == ".parquet":
        try:
            import pyarrow  # noqa: F401
        except ImportError:
            raise MissingDependency(f"--results {str(file)!r}: Parquet needs pyarrow, which is not installed; "
                                    f"install it with `pip install pyarrow`, or write a .csv table.") from None
    if file.parent != Path("") and not file.parent.is_dir():
        raise InvalidInput(f"--results {str(file)!r}: the folder {str(file.parent)!r} does not exist; create it "
                           f"or write elsewhere.")
    return file


def write_table(records: Iterable[JobRecord], file) -> Path:
    """The results table, one row per record (CSV, or Parquet by the extension), replaced in one step."""
    file = check_table_file(file)
    records = list(records)
    limits = sorted({name for record in records for name in record.utilisation})
    rows = [record.row(limits) for record in records]
    partial = file.with_name(f".{file.name}.partial")
    if file.suffix.lower() == ".parquet":
        import pyarrow
        import pyarrow.parquet

        pyarrow.parquet.write_table(pyarrow.Table.from_pylist(rows), partial)
    else:
        with partial.open("w", newline="") as stream:
            writer = csv.DictWriter(stream, fieldnames=list(rows[0]) if rows else ["job_id", "status"])
            writer.writeheader()
            writer.writerows(rows)
    os.replace(partial, file)
    return file
