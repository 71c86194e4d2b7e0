"""The exponential path-following law of Sørdalen and Canudas de Wit (1993) for a unicycle cart.

The point law (Section II) and the Section III sequencer, the route planner, the simulator and
the robustness sweeps of the Rust crate ``sordalen``, with numpy arrays in and out and the same
numbers, bit for bit, as the crate and its command line ``sordalen``.

>>> import sordalen as so
>>> law = so.PointLaw(so.Gains(1.35, 4.60), (0.0, 0.0, 0.0))
>>> law.command((-2.0, 0.0, 0.0))
(2.7, 0.0)

Errors on bad input raise :class:`SordalenError`, a :class:`ValueError` whose message names
the field, waypoint or route pose at fault. A panic inside the library (a bug) raises
:class:`RuntimeError` naming the call.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path as _FsPath
from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

from ._sordalen import (
    PHASES,
    CircleMap,
    FitReport,
    Fitted,
    Gains,
    Limits,
    Path,
    Planner,
    PointLaw,
    Route,
    Sequencer,
    SordalenError,
    StepResult,
    Waypoint,
    __version__,
)
from . import _sordalen

__all__ = [
    "PHASES",
    "CircleMap",
    "FitReport",
    "Fitted",
    "Gains",
    "Limits",
    "Path",
    "Planner",
    "PointLaw",
    "Route",
    "Sequencer",
    "Simulation",
    "SordalenError",
    "StepResult",
    "Sweep",
    "Waypoint",
    "merge",
    "robustness",
    "simulate",
]

PHASES = tuple(PHASES)
_PHASE_NAMES = np.array(PHASES)

Scenario = Union[str, "os.PathLike[str]", Dict[str, Any]]
PoseLike = Union[Tuple[float, float, float], Sequence[float], np.ndarray]
RoutePoseLike = Union[PoseLike, Tuple[float, float, float, float]]
DensePoseLike = Union[Tuple[float, float], Tuple[float, float, Optional[float]], Sequence[float]]


def _fspath(p):
    return None if p is None else os.fspath(p)


@dataclass(frozen=True, eq=False)
class Simulation:
    """A scenario run, as ``sordalen simulate`` writes it.

    ``t, x, y, theta, v, omega`` are float64 arrays (one entry per sample, as the rows of
    trajectory.csv), ``index`` the 1-based index I (int64), ``phase`` the phase names (a numpy
    string array) and ``phase_code`` their positions in :data:`PHASES`. ``switches`` holds the
    columns of switches.csv (``t, to_index, v_before, v_after, x, y, theta``); ``summary`` is
    summary.json as a dict and ``summary_json`` its text, byte for byte the command line's.
    """

    t: np.ndarray
    x: np.ndarray
    y: np.ndarray
    theta: np.ndarray
    v: np.ndarray
    omega: np.ndarray
    index: np.ndarray
    phase: np.ndarray
    phase_code: np.ndarray
    switches: Dict[str, np.ndarray]
    summary: Dict[str, Any]
    summary_json: str
    warnings: List[str] = field(default_factory=list)

    def __len__(self) -> int:
        return len(self.t)


def simulate(
    scenario: Scenario,
    *,
    name: Optional[str] = None,
    directory: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Simulation:
    """Run a scenario as ``sordalen simulate`` does and return its trajectory as arrays.

    ``scenario`` is a file path (a ``str`` without a newline, or a ``pathlib.Path``), TOML text
    (a ``str`` with a newline) or a dict in the layout of a scenario file (for example what
    ``tomllib.load`` gives). ``name`` is the scenario's name in the summary (default: the file
    name, or ``"scenario"``). A ``[dense]`` pose file is read relative to the scenario file's
    directory, or for text and dicts to ``directory``. The run releases the GIL. Raises
    :class:`SordalenError` naming the field on invalid input.
    """
    import json

    raw = _sordalen._simulate(scenario, name, _fspath(directory))
    codes = raw["phase_code"]
    return Simulation(
        t=raw["t"],
        x=raw["x"],
        y=raw["y"],
        theta=raw["theta"],
        v=raw["v"],
        omega=raw["omega"],
        index=raw["index"],
        phase=_PHASE_NAMES[codes],
        phase_code=codes,
        switches=dict(raw["switches"]),
        summary=json.loads(raw["summary_json"]),
        summary_json=raw["summary_json"],
        warnings=list(raw["warnings"]),
    )


@dataclass(frozen=True, eq=False)
class Sweep:
    """A robustness sweep or one shard of it, as ``sordalen robustness`` writes it.

    ``runs`` holds one array per column of runs.csv (one entry per run, sorted by cell and
    run; NaN where the CSV leaves a field empty); ``cells`` the per-cell statistics of
    cells.json as dicts and ``header`` the sweep's description; ``runs_csv``, ``cells_json`` and
    ``svg`` are the three files, byte for byte the command line's; ``shard`` is ``(k, n)`` or
    ``None`` for the whole sweep. It pickles, so a Dask task can return it.
    """

    runs: Dict[str, np.ndarray]
    cells: List[Dict[str, Any]]
    header: Dict[str, Any]
    shard: Optional[Tuple[int, int]]
    runs_csv: str
    cells_json: str
    svg: str
    table: str

    def write(self, directory: Union[str, "os.PathLike[str]"]) -> None:
        """Write runs.csv, cells.json and robustness.svg into ``directory`` (created if missing)."""
        d = _FsPath(directory)
        d.mkdir(parents=True, exist_ok=True)
        for name, text in (
            ("runs.csv", self.runs_csv),
            ("cells.json", self.cells_json),
            ("robustness.svg", self.svg),
        ):
            with open(d / name, "w", encoding="utf-8", newline="") as f:
                f.write(text)


def _sweep(raw: Dict[str, Any]) -> Sweep:
    import json

    report = json.loads(raw["cells_json"])
    cells = report.pop("cells")
    report.pop("shard", None)
    shard = raw["shard"]
    return Sweep(
        runs=dict(raw["runs"]),
        cells=cells,
        header=report,
        shard=tuple(shard) if shard is not None else None,
        runs_csv=raw["runs_csv"],
        cells_json=raw["cells_json"],
        svg=raw["svg"],
        table=raw["table"],
    )


def robustness(
    scenario: Scenario,
    *,
    runs: Optional[int] = None,
    shard: Optional[Tuple[int, int]] = None,
    name: Optional[str] = None,
    directory: Optional[Union[str, "os.PathLike[str]"]] = None,
) -> Sweep:
    """Run the ``[robustness]`` sweep of a scenario, or one shard of it.

    ``runs`` replaces the runs per cell; ``shard=(k, n)`` runs only the runs whose global index
    j = cell*runs + run has j mod n = k - 1 (1 <= k <= n), as ``--shard K/N`` does. The runs go
    in parallel on all cores with the GIL released; the result is the same on any number of
    threads and shards. Merge shards with :func:`merge`. ``name`` and ``directory`` as for
    :func:`simulate`.
    """
    shard = tuple(shard) if shard is not None else None
    return _sweep(_sordalen._robustness(scenario, runs, shard, name, _fspath(directory)))


def merge(shards: Sequence[Union[Sweep, str, "os.PathLike[str]"]]) -> Sweep:
    """Merge the shards 1/n .. n/n of one sweep into the whole sweep, as ``sordalen robustness
    merge`` does: its files are byte for byte those of the unsharded sweep.

    Each shard is a :class:`Sweep` or a directory holding a shard's runs.csv and cells.json.
    Shards of another sweep, a missing or repeated shard raise :class:`SordalenError`.
    """
    parts = []
    for s in shards:
        if isinstance(s, Sweep):
            parts.append((s.cells_json, s.runs_csv))
        else:
            d = _FsPath(s)
            with open(d / "cells.json", encoding="utf-8") as f:
                cells_json = f.read()
            with open(d / "runs.csv", encoding="utf-8") as f:
                runs_csv = f.read()
            parts.append((cells_json, runs_csv))
    return _sweep(_sordalen._merge(parts))
