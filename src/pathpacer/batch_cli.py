"""``pathpacer batch JOB_OR_DIR... [--workers N | --scheduler ADDRESS] [--results FILE] [--out-dir DIR]``.

Plans every job (job files, folders of them, sweeps) on a local process pool, or on an existing Dask cluster
with ``--scheduler`` (or ``DASK_SCHEDULER_ADDRESS``); writes each job's outputs under its content hash in
``--out-dir`` and a results table; a second run plans only what is not there yet. docs/batch.md.
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

from .batch import SerialExecutor, check_table_file, machine_workers, plan_many, write_table
from .cluster import ADDRESS_VARIABLE, connect, describe
from .errors import InvalidInput
from .progress import Progress

DEFAULT_OUT_DIR = "pathpacer-batch"
SHOWN_FAILURES = 20     # failed jobs listed on stderr; the table has them all


def add_batch_parser(commands):
    b = commands.add_parser(
        "batch", help="plan many jobs (files, folders, sweeps) on a local pool or a Dask cluster",
        description="Plan every job of the given job files and folders (every .yaml, .yml, .json directly inside; "
                    "a file with a sweep key stands for all its combinations), on a local process pool or, with "
                    "--scheduler, on an existing Dask cluster. Each job's outputs go to OUT_DIR/<content hash>/ "
                    "(the files the job names, job.yaml, record.json), written in one step; a job whose folder is "
                    "complete is not planned again (--force plans it anyway). A results table lists every job "
                    "once: status, duration, plan time, the most utilised limit, outputs, error.",
        epilog="exit codes: 0 when every job planned, else the worst job's code (2 invalid, 3 infeasible, 4 solver "
               "or verification failure)")
    b.add_argument("jobs", nargs="+", metavar="JOB_OR_DIR", help="job files (.yaml, .yml, .json) or folders of them")
    where = b.add_mutually_exclusive_group()
    where.add_argument("--workers", type=_count, metavar="N",
                       help=f"processes of the local pool (default: one per core, {machine_workers()} here); 1 plans "
                            f"in this process")
    where.add_argument("--scheduler", metavar="ADDRESS",
                       help=f"plan on the Dask cluster of this scheduler, e.g. tcp://host:8786 (default: "
                            f"${ADDRESS_VARIABLE} if set); needs the extra: pip install 'pathpacer[cluster]'")
    b.add_argument("--results", metavar="FILE",
                   help="results table, .csv or .parquet (needs pyarrow) (default: OUT_DIR/results.csv)")
    b.add_argument("--out-dir", default=DEFAULT_OUT_DIR, metavar="OUT_DIR",
                   help=f"folder of the jobs' outputs, one folder per job named by its content hash "
                        f"(default: {DEFAULT_OUT_DIR})")
    b.add_argument("--force", action="store_true", help="plan again the jobs whose outputs are already in OUT_DIR")
    b.add_argument("--chunk", type=_count, metavar="K",
                   help="jobs per task (default: enough for 10 ms of planning per task, from the jobs done so far)")
    b.add_argument("--progress", action="store_true", help="show the progress bar even when stderr is not a terminal")
    b.add_argument("--quiet", "-q", action="store_true", help="print nothing but errors")
    b.set_defaults(run=cmd_batch)
    return b


def _count(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a whole number") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"{text!r} must be ≥ 1")
    return value


def cmd_batch(args) -> int:
    echo = (lambda *_: None) if args.quiet else print
    out_dir = Path(args.out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise InvalidInput(f"--out-dir {str(out_dir)!r} is a file, not a folder; give a folder for the outputs.")
    out_dir.mkdir(parents=True, exist_ok=True)
    results = check_table_file(args.results if args.results is not None else out_dir / "results.csv")
    address = args.scheduler or (os.environ.get(ADDRESS_VARIABLE) if args.workers is None else None)
    client = connect(address, label="--scheduler" if args.scheduler else f"${ADDRESS_VARIABLE}") if address else None
    workers = args.workers or machine_workers()
    if client is not None:
        executor, where = client, describe(client)
    elif workers == 1:
        executor, where = SerialExecutor(), "this process"
    else:
        executor, where = None, f"a local pool of {workers} processes"
    enabled = False if args.quiet else (True if args.progress else None)
    try:
        echo(f"planning on {where}; outputs in {out_dir}/")
        records = plan_many(args.jobs, executor, chunk=args.chunk, out_dir=out_dir, force=args.force,
                            workers=workers, progress=lambda total: Progress(total, "planning", enabled=enabled,
                                                                             delay_s=0.0 if args.progress else 0.5))
    finally:
        if client is not None:
            client.close()
    write_table(records, results)
    failed = [r for r in records if not r.ok]
    for record in failed[:SHOWN_FAILURES]:
        print(f"error: {record.job_id}: {record.status.value}: {record.message}", file=sys.stderr)
    if len(failed) > SHOWN_FAILURES:
        print(f"error: ... and {len(failed) - SHOWN_FAILURES} more failed jobs (see {results})", file=sys.stderr)
    reused = sum(r.reused for r in records if r.ok)
    planned = len(records) - len(failed)
    echo(f"{len(records)} job{'s' * (len(records) != 1)}: {planned} planned ({planned - reused} now, {reused} "
         f"already in {out_dir}/)" + (f", {len(failed)} failed" if failed else "") + f"; results in {results}")
    return max((r.exit_code for r in records), default=0)

