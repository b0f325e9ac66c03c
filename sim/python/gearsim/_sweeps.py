"""Many runs: a sweep file's points in worker processes (batch), and the backlash study (study),
over the library's BatchOptions and StudyOptions."""

import os
from pathlib import Path

from . import _gearsim
from ._errors import ConfigError
from ._values import output_folder, overrides, read_summary


def _jobs(jobs):
    if jobs is None:
        return os.cpu_count() or 1
    if not isinstance(jobs, int) or not 1 <= jobs <= 1024:
        raise ConfigError.of_argument(
            f"--jobs {jobs!r}", "jobs", f"expected an integer in 1..1024, got {jobs!r}"
        )
    return jobs


class BatchResult:
    """A finished batch: `counts` (points per status), `summary` (summary.csv as one dict per
    point, numbers as numbers, empty cells None), `out` (its folder), `exit_code` (what
    `gearsim batch` exits with for it: 0 every point met its specs, 1 a spec failed, 2 a point's
    scenario was refused, 3 a point diverged, 5 a point did not finish; the worst of them)."""

    def __init__(self, out: Path, counts: dict):
        self.out = out
        self.exit_code: int = counts.pop("exit_code")
        self.counts = counts
        self.summary: list = read_summary(out / "summary.csv")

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


def batch(sweep, jobs=None, out=None, shard="1/1", save_runs=False, point_timeout_s=0.0,
          colour_by=None, progress=None) -> BatchResult:
    """Runs every point of a sweep file as `gearsim batch` does (forked worker processes,
    resumable, and a folder's sweep may grow: OUT/summary.csv and OUT/manifest.json). `out`
    defaults to a new temporary folder; `jobs` to the machine's cores; `colour_by` an axis whose
    value colours the report's points (default: their status); `progress(done, total)` is called
    after each finished point."""
    jobs = _jobs(jobs)
    with output_folder(out, "batch") as folder:
        counts = _gearsim.batch(os.fspath(sweep), os.fspath(folder), jobs, shard, save_runs,
                                float(point_timeout_s), colour_by or "", progress)
        return BatchResult(folder, counts)


class StudyResult:
    """A finished backlash study: `out` (its folder: report.md, report.html, summary.csv,
    plots/), `summary` (summary.csv as one dict per run), `report` (report.md's text),
    `worst_case`, `worst_video` (the MP4 with video_worst, else None), `tolerances` (one line per
    controller with max_cycle_deg), `swept_key` and `exit_code` (as `gearsim study` exits)."""

    def __init__(self, out: Path, d: dict):
        self.out = out
        self.summary: list = read_summary(out / "summary.csv")
        self.report: str = (out / "report.md").read_text(encoding="utf-8")
        self.worst_case: str = d["worst_case"]
        self.worst_video = None if d["worst_video"] is None else Path(d["worst_video"])
        self.tolerances: list = list(d["tolerances"])
        self.swept_key: str = d["swept_key"]
        self.exit_code: int = d["exit_code"]

    def __repr__(self) -> str:
        return f"<gearsim.StudyResult {self.out}: {len(self.summary)} rows; worst {self.worst_case}>"


# The swept quantity's argument, the library's name for it, and whether it may be negative.
_QUANTITIES = {
    "play_deg": ("play", False),
    "centre_error_mm": ("centre_distance_error", True),
    "thinning_mm": ("thinning", False),
    "runout_mm": ("runout", False),
    "grade": ("grade", False),
    "set_point_deg": ("set_point", True),
}


def _values(name, given):
    if isinstance(given, str):  # "START:STOP:STEP", as the CLI takes it
        return _gearsim.sweep_range(given, name, _QUANTITIES[name][1])
    return [float(v) for v in given]


def study(scenes, play_deg=None, *, centre_error_mm=None, thinning_mm=None, runout_mm=None,
          grade=None, set_point_deg=None, set=None, jobs=None, out=None, progress=None,
          **options) -> StudyResult:
    """`gearsim study backlash SCENE...`: one servo scene per controller, the play swept in
    `play_deg` (default "0:2:0.1"), or a tolerance of the teeth law in `centre_error_mm` or
    `thinning_mm`, or the wheels as made in `runout_mm` or `grade` (of `wheels`), or the set
    point in `set_point_deg`; each a "START:STOP:STEP" text or a list of values. The other
    keyword arguments are StudyOptions' fields (sim/study/study.h; defaults the CLI's): mesh,
    wheels, kick_deg_s, seed, window_s, video_worst, map_gain_scales, map_restitutions,
    max_cycle_deg. `out` defaults to a new temporary folder; `progress(done, total)` counts the
    runs."""
    if isinstance(scenes, (str, os.PathLike)):
        scenes = [scenes]
    given_quantities = (("play_deg", play_deg), ("centre_error_mm", centre_error_mm),
                        ("thinning_mm", thinning_mm), ("runout_mm", runout_mm), ("grade", grade),
                        ("set_point_deg", set_point_deg))
    swept = {k: v for k, v in given_quantities if v is not None}
    if len(swept) > 1:
        raise ConfigError.of_argument(
            "study", "/".join(swept), "give one swept quantity: " + ", ".join(_QUANTITIES)
        )
    name, given = next(iter(swept.items())) if swept else ("play_deg", "0:2:0.1")
    o = _gearsim.StudyOptions()
    for field, value in options.items():
        if field not in ("mesh", "wheels", "kick_deg_s", "seed", "window_s", "video_worst",
                         "map_gain_scales", "map_restitutions", "max_cycle_deg"):
            raise TypeError(f"study() got an unexpected argument {field!r}")
        setattr(o, field, value)
    o.scenes = [os.fspath(s) for s in scenes]
    o.values = _values(name, given)
    o.overrides = overrides(set)
    o.jobs = _jobs(jobs)
    given_arguments = [f"{name}={given!r}"] + [
        f"{k}={v!r}" for k, v in (("set", set), ("jobs", jobs), *options.items()) if v is not None
    ]
    o.command_line = f"gearsim.study({o.scenes!r}, {', '.join(given_arguments)})"
    with output_folder(out, "study") as folder:
        o.out = os.fspath(folder)
        return StudyResult(folder, _gearsim.study(o, _QUANTITIES[name][0], progress))
