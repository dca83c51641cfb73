"""Solver backends: one module per backend, a table of what each can do, one status vocabulary.

Each backend module ``pathpacer.solvers.<module>`` has ``engine(family, bounds, col_caps, z_start, z_end)``,
which returns the object that solves a plan's problem step after step (``solve(batches, x_reference, coarse)``
→ SolverOutcome; ``rows(batches, x_reference)`` → every row, for the diagnosis of an infeasible plan). A new
backend is one module plus one entry in ``BACKENDS``.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

from ..errors import InvalidInput, SolverNotFound
from .status import SolverOutcome, Status


@dataclass(frozen=True)
class Backend:
    """A solver backend and its capabilities.

    methods: the planning methods it serves. incremental_rows: it keeps one model through a plan and takes
    rows as they are found broken (row generation) instead of solving the whole problem each step.
    precision: the relative accuracy of its durations (the sequential scheme stops once its steps fall below).
    requires: the Python modules it imports; install: the command that brings them.
    """

    name: str
    module: str
    methods: tuple[str, ...]
    incremental_rows: bool
    precision: float
    requires: tuple[str, ...]
    install: str
    description: str

    def engine(self, family, bounds, col_caps, z_start: float, z_end: float):
        """The object that solves ``family``'s problem through a plan (see the module's docstring)."""
        return load(self.name).engine(family, bounds, col_caps, z_start, z_end)


BACKENDS = {backend.name: backend for backend in (
    Backend("reachability", "reachability", ("linear",), False, 1e-12, ("pathpacer._core",),
            "pip install -e . (builds the compiled core; needs cargo)",
            "backward controllable sets and a greedy forward pass over rows that couple neighbouring nodes; "
            "O(N), compiled (rust/src/reachability.rs)"),
    Backend("highs", "highs", ("linear", "bspline"), True, 1e-9, ("highspy",), "pip install highspy",
            "HiGHS dual simplex, row generation in one live model: the LP's exact optimum"),
    Backend("clarabel", "clarabel", ("socp",), False, 2e-5, ("clarabel",), "pip install clarabel",
            "Clarabel interior point for the min-time SOCP"),
)}

# the backend each method uses unless told otherwise
DEFAULT = {"linear": "reachability", "bspline": "highs", "socp": "clarabel"}


def load(name: str):
    """The backend module of ``name``; SolverNotFound (with the install command) if it cannot be imported."""
    backend = find(name)
    try:
        return importlib.import_module(f"{__name__}.{backend.module}")
    except ImportError as err:
        raise SolverNotFound(f"solver {name!r} is not available ({err}); install it with: {backend.install}") from err


def find(name: str) -> Backend:
    """The table entry of ``name``; SolverNotFound naming the known backends if there is none."""
    if name not in BACKENDS:
        raise SolverNotFound(f"unknown solver {name!r}; known solvers: {', '.join(map(repr, BACKENDS))}.")
    return BACKENDS[name]


def for_method(method: str, name: str | None = None) -> Backend:
    """The backend that solves ``method``: ``name``'s, or the method's default; InvalidInput if it does not
    serve the method, SolverNotFound if it is not installed."""
    backend = find(DEFAULT[method] if name is None else name)
    if method not in backend.methods:
        serving = [b.name for b in BACKENDS.values() if method in b.methods]
        raise InvalidInput(f"plan: solver {backend.name!r} does not solve method {method!r} (it serves "
                           f"{', '.join(map(repr, backend.methods))}); for {method!r} use "
                           f"{' or '.join(map(repr, serving))}.")
    load(backend.name)
    return backend


def available_solvers() -> list[str]:
    """The names of the backends that can be imported here."""
    names = []
    for name, backend in BACKENDS.items():
        try:
            for module in backend.requires:
                importlib.import_module(module)
        except ImportError:
            continue
        names.append(name)
    return names


__all__ = ["BACKENDS", "DEFAULT", "Backend", "SolverOutcome", "Status", "available_solvers", "find", "for_method",
           "load"]
