"""gearsim from Python: run, load, analyse and sweep scenes as the command line does.

    import gearsim
    r = gearsim.run("scenes/servo_pid.yaml", set={"plant.meshes.motor_load.backlash_deg": 1})
    r.metrics["settling_time_s"]        # metrics.json, as a dict
    r.series["load.angle_deg"]          # one numpy array per recorded signal ("t_s" the time)
    r.to_pandas()                       # the same as a DataFrame indexed by t_s (needs pandas)

Every function goes through the same C++ calls as its CLI subcommand, so results are bit-identical
to the CLI's. The GIL is released while a scene runs: Python threads run scenes in parallel.
Bad input raises ConfigError (file, line, column, key), a run that fails numerically
SimulationError (time_s, signal).
"""

from __future__ import annotations

import csv
import json
import os
import re
from pathlib import Path
from typing import Any, Callable, Iterable, Mapping

from . import _gearsim

__version__ = _gearsim.version

__all__ = [
    "ConfigError",
    "GearsimError",
    "InternalError",
    "SimulationError",
    "BatchResult",
    "RunResult",
    "analyze",
    "batch",
    "keys",
    "load",
    "run",
]


class GearsimError(Exception):
    """Every error gearsim raises on purpose."""


class ConfigError(GearsimError, ValueError):
    """Bad input: a scene or sweep file, a `set` override, an argument.

    `location` is where, as the CLI prints it: "file:line:column", a file alone, "--set
    key=value" for an override (then `file`, `line` and `column` are None and `override` is the
    "key=value"), or an option such as "--shard 3/2" or "--jobs 0" (`file` None). `key` is the
    dotted key path, `problem` what was expected.
    """

    def __init__(self, message: str, location: str, key: str, problem: str):
        super().__init__(message)
        self.location = location
        self.key = key
        self.problem = problem
        self.file: str | None = location
        self.line: int | None = None
        self.column: int | None = None
        self.override: str | None = None
        placed = re.fullmatch(r"(.*):(\d+):(\d+)", location, re.DOTALL)
        if placed:
            self.file, self.line, self.column = placed[1], int(placed[2]), int(placed[3])
        elif location.startswith("--set "):
            self.file, self.override = None, location[len("--set ") :]
        elif location.startswith("--"):
            self.file = None  # an option of the call, not a file


class SimulationError(GearsimError, RuntimeError):
    """A run that failed numerically (NaN, Inf, a state out of the model's validity)."""

    def __init__(self, message: str, time_s: float, signal: str, problem: str):
        super().__init__(message)
        self.time_s = time_s
        self.signal = signal
        self.problem = problem


class InternalError(GearsimError, RuntimeError):
    """One of gearsim's own invariants broke: a bug in gearsim, never the input."""


def _yaml_value(value: Any) -> str:
    """A Python value as the YAML text of a --set override."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (int, float)):
        return repr(value)  # the shortest text that reads back to the same double
    if isinstance(value, str):
        return value  # YAML as the CLI takes it, e.g. "{type: sine, volts: 0.6}"
    if isinstance(value, (Mapping, list, tuple)):
        return json.dumps(value)  # JSON is YAML's flow style
    raise TypeError(f"cannot write {type(value).__name__} {value!r} as a scene value")


def _overrides(set: Mapping[str, Any] | Iterable[str] | None) -> list[str]:
    """{"a.b": 1} or ["a.b=1"] as the CLI's --set arguments, in order."""
    if set is None:
        return []
    if isinstance(set, str):
        raise TypeError('set: give a dict {"key": value} or a list of "key=value" strings')
    if isinstance(set, Mapping):
        return [f"{key}={_yaml_value(value)}" for key, value in set.items()]
    return [str(item) for item in set]


class RunResult:
    """One run: `metrics` (metrics.json without its `scenario`), `scenario` (what ran, every key
    resolved), `events`, `passed`, and the record as `series` (a numpy array per signal, "t_s"
    first, one row per control step) or `to_pandas()`."""

    def __init__(self, metrics_json: str, record: _gearsim.Record):
        document = json.loads(metrics_json)
        self.scenario: dict = document.pop("scenario")
        self.metrics: dict = document
        self.events: list[dict] = document["events"]
        self.passed: bool = document["passed"]
        self.input_hash: str = document["input_hash"]
        self._record = record
        self._series: dict | None = None

    @property
    def signals(self) -> list[str]:
        """The recorded signal names, in the CSV's column order (without "t_s")."""
        return list(self._record.names)

    @property
    def series(self) -> dict:
        """{"t_s": times, name: values, ...} as numpy arrays; made on first use."""
        if self._series is None:
            series = {"t_s": self._record.times()}
            for name in self._record.names:
                series[name] = self._record.column(name)
            self._series = series
        return self._series

    def to_pandas(self):
        """The record as a pandas DataFrame indexed by t_s (pandas must be installed)."""
        import pandas

        return pandas.DataFrame(self.series).set_index("t_s")

    def __repr__(self) -> str:
        verdict = "PASS" if self.passed else "FAIL"
        return (
            f"<gearsim.RunResult {self.metrics['scenario_file']}: {self._record.rows} rows, "
            f"{len(self._record.names)} signals, {verdict}>"
        )


def run(
    scene: str | os.PathLike,
    set: Mapping[str, Any] | Iterable[str] | None = None,
    out: str | os.PathLike | None = None,
) -> RunResult:
    """Simulates a scene as `gearsim run` does. `set` overrides keys ({"controller.kp": 12} or
    ["controller.kp=12"]); with `out`, also writes OUT/timeseries.csv and OUT/metrics.json,
    byte-identical to the CLI's."""
    metrics, record = _gearsim.run(
        os.fspath(scene), _overrides(set), None if out is None else os.fspath(out)
    )
    return RunResult(metrics, record)


def load(scene: str | os.PathLike, set: Mapping[str, Any] | Iterable[str] | None = None) -> dict:
    """Validates a scene and returns what would run: every key resolved, in SI keys (metrics.json's
    `scenario`)."""
    return json.loads(_gearsim.load(os.fspath(scene), _overrides(set)))


def keys() -> list[dict]:
    """Every scenario key, from the schema the loader checks: one dict per row of scenes/README.md's
    tables (`gearsim keys`), with `table`, `names` (every name the key may be given by), `unit`,
    `default`, `range` (in words, "" if none) and `meaning`."""
    return list(_gearsim.keys())


def analyze(
    scene: str | os.PathLike, set: Mapping[str, Any] | Iterable[str] | None = None
) -> dict:
    """The linear analysis of a scene, as `gearsim analyze --json` prints it."""
    return json.loads(_gearsim.analyze(os.fspath(scene), _overrides(set)))


def _summary_value(text: str) -> Any:
    if text == "":
        return None
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


class BatchResult:
    """A finished batch: `counts` (points per status), `summary` (summary.csv as one dict per
    point, numbers as numbers, empty cells None), `out` (its folder), `exit_code` (what
    `gearsim batch` exits with for it: 0 every point met its specs, 1 a spec failed, 2 a point's
    scenario was refused, 3 a point diverged, 5 a point did not finish; the worst of them)."""

    def __init__(self, out: Path, counts: dict):
        self.out = out
        self.exit_code: int = counts.pop("exit_code")
        self.counts = counts
        with open(out / "summary.csv", newline="", encoding="utf-8") as f:
            self.summary: list[dict] = [
                {key: _summary_value(value) for key, value in row.items()}
                for row in csv.DictReader(f)
            ]

    def to_pandas(self):
        """summary.csv as a pandas DataFrame (pandas must be installed)."""
        import pandas

        return pandas.read_csv(self.out / "summary.csv")

    def __repr__(self) -> str:
        c = self.counts
        return (
            f"<gearsim.BatchResult {self.out}: {c['total']} points, {c['ok']} ok, "
            f"{c['spec_failed']} spec_failed, {c['diverged']} diverged, {c['invalid']} invalid, "
            f"{c['error']} error>"
        )


def batch(
    sweep: str | os.PathLike,
    jobs: int | None = None,
    out: str | os.PathLike = "out/batch",
    shard: str = "1/1",
    save_runs: bool = False,
    point_timeout_s: float = 0.0,
    progress: Callable[[int, int], None] | None = None,
) -> BatchResult:
    """Runs every point of a sweep file as `gearsim batch` does (forked worker processes,
    resumable, OUT/summary.csv and OUT/manifest.json). `jobs` defaults to the machine's cores;
    `progress(done, total)` is called after each finished point."""
    if jobs is None:
        jobs = os.cpu_count() or 1
    if not isinstance(jobs, int) or not 1 <= jobs <= 1024:
        problem = f"expected an integer in 1..1024, got {jobs!r}"
        raise ConfigError(f"--jobs {jobs!r}: jobs: {problem}", f"--jobs {jobs!r}", "jobs", problem)
    counts = _gearsim.batch(
        os.fspath(sweep), os.fspath(out), jobs, shard, save_runs, float(point_timeout_s), progress
    )
    return BatchResult(Path(out), counts)
