"""scree: a soft-sphere DEM simulator for granular flow, from Python.

The same library as the ``scree`` command line, without a process between:

- :class:`Scenario` -- ``Scenario.load(path, set={...})`` reads and checks a
  scenario as ``scree check`` does; ``scenario.check()`` gives the derived
  quantities (``scree check --json``).
- :class:`Simulation` -- ``Simulation(scenario, threads=2)``; ``step(n)``,
  ``run(until=t)``; the state as read-only numpy views (``positions``,
  ``velocities``, ``angular_velocities``, ``radii``, ``ids``, ...);
  ``contacts()``; ``checkpoint(path)`` and ``Simulation.resume(path)``;
  ``step(n, checked=True)`` runs the blow-up checks of ``scree run``.
- :func:`run` and :func:`resume` -- a run directory as ``scree run`` and
  ``scree resume`` write it (the same bits).
- :func:`reproduce` -- the paper's model matrix of a case with its
  report, as ``scree reproduce`` writes it (the same bits).
- :func:`open_run` -- a run directory read back: ``series``, ``frames``,
  ``summary``, ``analyze()`` (``scree analyze --json``).

Errors: :class:`ScenarioError` (a ``ValueError``) for a wrong scenario or
override, ``ValueError`` for another unusable input, :class:`RunError`
(a ``RuntimeError``) for a failure while working, :class:`BlowUpError` (a
``RunError``) for a run whose state became unphysical. Ctrl-C while
stepping raises ``KeyboardInterrupt`` at the end of a step. See
docs/python.md.
"""

from __future__ import annotations

import json
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any, Dict, Optional, Union

from ._scree import (
    BlowUpError,
    RunError,
    Scenario,
    ScenarioError,
    Simulation,
    __version__,
)
from . import _scree

__all__ = [
    "BlowUpError",
    "Frame",
    "Frames",
    "RunDir",
    "RunError",
    "Scenario",
    "ScenarioError",
    "Simulation",
    "__version__",
    "open_run",
    "reproduce",
    "resume",
    "run",
]

PathLike = Union[str, "os.PathLike[str]"]


class Frame:
    """One particle frame of a run: ``time`` (s), ``path`` (its VTU file),
    and its arrays in file order, read from the file on first use:
    ``ids`` (N,) uint32, ``positions``, ``velocities``,
    ``angular_velocities`` (N, 3) float64, ``radii`` (N,) float64."""

    __slots__ = ("time", "path", "_data")

    def __init__(self, time: float, path: PathLike):
        self.time = float(time)
        self.path = Path(path)
        self._data: Optional[Dict[str, Any]] = None

    def arrays(self) -> Dict[str, Any]:
        """The frame's arrays as a dict (read once, then kept)."""
        if self._data is None:
            self._data = _scree.read_frame(str(self.path))
        return self._data

    @property
    def ids(self):
        return self.arrays()["ids"]

    @property
    def positions(self):
        return self.arrays()["positions"]

    @property
    def velocities(self):
        return self.arrays()["velocities"]

    @property
    def angular_velocities(self):
        return self.arrays()["angular_velocities"]

    @property
    def radii(self):
        return self.arrays()["radii"]

    def __len__(self) -> int:
        return len(self.ids)

    def __repr__(self) -> str:
        return f"<scree.Frame t = {self.time} s: {self.path.name}>"


class Frames(Sequence):
    """The particle frames of a run directory (from ``particles.pvd``), in
    time order; indexing gives a :class:`Frame`, whose file is read only
    when its arrays are used. ``times`` lists the frames' times."""

    def __init__(self, index):
        self._index = [(float(t), Path(p)) for t, p in index]

    @property
    def times(self):
        import numpy as np

        return np.array([t for t, _ in self._index], dtype=np.float64)

    def __len__(self) -> int:
        return len(self._index)

    def __getitem__(self, k):
        if isinstance(k, slice):
            return [Frame(t, p) for t, p in self._index[k]]
        t, p = self._index[k]
        return Frame(t, p)

    def near(self, time: float) -> Frame:
        """The frame nearest to ``time`` (s)."""
        if not self._index:
            raise IndexError("the run has no frames")
        k = min(range(len(self._index)), key=lambda i: abs(self._index[i][0] - time))
        return self[k]

    def __repr__(self) -> str:
        return f"<scree.Frames: {len(self)} frames>"


class RunDir:
    """A run directory written by ``scree run`` or :func:`run`.

    - ``series``: ``series.csv``, as a pandas DataFrame when pandas imports,
      else a dict of float64 arrays (column name to array);
    - ``frames``: the particle frames (:class:`Frames`, read lazily);
    - ``summary``: ``summary.json`` as a dict (``None`` while the run has
      not finished);
    - ``analyze()``: the case's metrics, as ``scree analyze --json`` prints.
    """

    def __init__(self, path: PathLike):
        self.path = Path(path)
        if not self.path.is_dir():
            raise ValueError(f"{self.path}: not a directory")

    @property
    def series(self):
        names, columns = _scree.read_series(str(self.path))
        try:
            import pandas as pd
        except ImportError:
            return {n: columns[n] for n in names}
        return pd.DataFrame({n: columns[n] for n in names}, columns=names)

    @property
    def frames(self) -> Frames:
        return Frames(_scree.frame_index(str(self.path)))

    @property
    def summary(self) -> Optional[Dict[str, Any]]:
        p = self.path / "summary.json"
        if not p.is_file():
            return None
        with open(p, encoding="utf-8") as f:
            return json.load(f)

    def analyze(self) -> Dict[str, Any]:
        """The metrics of the finished run (drum, ledge, hopper or furnace), the same dict as
        ``scree analyze DIR --json`` prints."""
        return _scree.analyze(str(self.path))

    def __repr__(self) -> str:
        return f"<scree.RunDir {str(self.path)!r}>"


def open_run(path: PathLike) -> RunDir:
    """The run directory at ``path`` (see :class:`RunDir`)."""
    return RunDir(path)


def run(
    scenario: Scenario,
    out: PathLike,
    threads: Optional[int] = None,
    force: bool = False,
    allow_large: bool = False,
) -> RunDir:
    """Runs ``scenario`` to its end into the run directory ``out``, as
    ``scree run SCENARIO --out OUT`` does (the same files, the same bits);
    returns it opened. ``threads``: worker threads, 1 to 4 per core
    (default: one per core);
    ``force``: replace scree's files in a non-empty ``out``;
    ``allow_large``: run even if the estimate exceeds this machine's
    memory or free disk. Ctrl-C writes a checkpoint and raises
    ``KeyboardInterrupt``; :func:`resume` continues."""
    _scree.run(scenario, os.fspath(out), threads, force, allow_large)
    return RunDir(out)


def resume(
    dir: PathLike,
    until: Optional[float] = None,
    from_: Optional[PathLike] = None,
    threads: Optional[int] = None,
    allow_large: bool = False,
    meshes: Optional[dict] = None,
) -> RunDir:
    """Continues the run in ``dir`` from its newest checkpoint (or
    ``from_``) to ``until`` seconds (default: its scenario's duration), as
    ``scree resume`` does; returns it opened. ``allow_large``: resume even
    if the rest of the run's estimate exceeds this machine's memory or the
    free disk of ``dir``. ``meshes``: ``{wall name: path}`` for mesh files
    that have moved since the run started (each must hold the same mesh),
    as ``--mesh WALL=PATH``."""
    _scree.resume(
        os.fspath(dir),
        until,
        None if from_ is None else os.fspath(from_),
        threads,
        allow_large,
        None if meshes is None else {k: os.fspath(v) for k, v in meshes.items()},
    )
    return RunDir(dir)


def reproduce(
    case: str,
    out: PathLike,
    duration: Optional[float] = None,
    jobs: Optional[int] = None,
    set: Any = None,
    scenario: Optional[PathLike] = None,
    times: Optional[Sequence[float]] = None,
    report_only: bool = False,
    force: bool = False,
    quiet: bool = True,
) -> Dict[str, Any]:
    """Runs the paper's model matrix of ``case`` (``"drum-60"``,
    ``"drum-100"``, ``"ledge"`` or ``"furnace"``) into ``out``, one run
    directory per combination, and writes its report (``report.md``,
    ``report.json``, ``plots/``, and ``pictures/`` but for the furnace), as ``scree reproduce CASE --out OUT`` does
    (the same files, the same bits); returns ``report.json`` as a dict.
    ``duration``: simulated seconds per combination (default: the
    scenario's); ``jobs``: combinations run at once, each on one thread
    (default 1; results do not depend on it); ``set``: overrides for every
    combination, as for :meth:`Scenario.load`; ``scenario``: a scenario
    file instead of the built-in one; ``times``: also draw pictures at
    these times (s); ``report_only``: run nothing, redo the report from the
    run directories in ``out``; ``force``: replace scree's files in
    existing run directories; ``quiet=False``: progress on stderr. Ctrl-C
    stops every combination after a checkpoint and raises
    ``KeyboardInterrupt``."""
    _scree.reproduce(
        case,
        os.fspath(out),
        duration,
        jobs,
        set,
        None if scenario is None else os.fspath(scenario),
        None if times is None else [float(t) for t in times],
        report_only,
        force,
        quiet,
    )
    with open(Path(out) / "report.json", encoding="utf-8") as f:
        return json.load(f)
