"""The Python module is as complete as the command line: design, tune, study, plot and video give
the CLI's bytes; analyze's models are the loop the analysis describes (its poles, its margins, its
predicted step through scipy.signal); the namespace is what __all__ says; folders are written
only where told, else in a new temporary folder.

Run from the repository root by ctest (PythonApi), as test_gearsim.py is.
"""

import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
import pytest
import scipy.signal

import gearsim
from support import cli

TEMP = Path(tempfile.gettempdir())
# Whole studies and the tour: minutes under the sanitizers (the C++ they call is checked there by
# the study's own tests); they run in the plain build, the README's test command.
heavy = pytest.mark.skipif(os.environ.get("GEARSIM_SANITIZED") == "1",
                           reason="whole studies run in the plain build")


def test_the_namespace_is_all_and_nothing_else():
    public = sorted(name for name in dir(gearsim) if not name.startswith("_"))
    assert public == sorted(gearsim.__all__)
    for stray in ("Any", "Callable", "csv", "json", "os", "re", "annotations", "numpy"):
        assert stray not in public


def poles_of(document_poles):
    return sorted_by_place([complex(p["re"], p["im"]) for p in document_poles])


def sorted_by_place(values):
    return sorted((complex(v) for v in values), key=lambda z: (round(z.real, 6), round(z.imag, 6)))


@pytest.mark.parametrize("scene", ["scenes/servo_pid.yaml", "scenes/maglev_cascade.yaml",
                                   "scenes/servo_integral.yaml"])
def test_the_analysis_models_have_the_poles_analyze_reports(scene):
    a = gearsim.analyze(scene)
    d = a.document
    z = sorted_by_place(np.linalg.eigvals(a.sampled_loop.A))
    expected = poles_of(d["sampled_loop"]["closed_loop_z_poles"])
    # |z| <= 1; LAPACK and Eigen differ by up to 4e-9 on the maglev's cascade (order 12)
    assert np.allclose(z, expected, rtol=0, atol=1e-7)
    assert a.sampled_loop.dt == d["sampled_loop"]["period_s"]
    assert np.array_equal(a.plant.A, np.array(d["plant"]["A"]))
    if "loop" in d:  # a single-block controller: L's closed loop is the continuous one
        s = sorted_by_place(np.linalg.eigvals(a.closed_loop.A))
        assert np.allclose(s, poles_of(d["loop"]["closed_loop_poles"]), rtol=1e-7)
    if scene.endswith("integral.yaml"):
        assert a.sampled_open_loop is None  # state feedback: no single block to break


def sampled_response(s, w):
    """L(e^jwT) = C (zI - A)^-1 B + D from the matrices (numpy's solver; scipy's dfreqresp goes
    through polynomials, too ill-conditioned for the maglev's cascade of order 12)."""
    z = np.exp(1j * w * s.dt)
    return (s.C @ np.linalg.solve(z * np.eye(len(s.A)) - s.A, s.B) + s.D)[0, 0]


@pytest.mark.parametrize("scene", ["scenes/servo_pid.yaml", "scenes/maglev_cascade.yaml"])
def test_the_sampled_open_loop_crosses_where_analyze_marks_the_margins(scene):
    a = gearsim.analyze(scene)
    margins = a.margins
    assert margins["gain_crossovers"] and margins["phase_crossovers"]
    for crossing in margins["gain_crossovers"]:
        response = sampled_response(a.sampled_open_loop, crossing["frequency_rad_s"])
        assert abs(response) == pytest.approx(1.0, rel=1e-6)
        phase = np.degrees(np.angle(response))
        assert (phase + 180.0) % 360.0 == pytest.approx(crossing["phase_margin_deg"] % 360.0, abs=1e-4)
    for crossing in margins["phase_crossovers"]:
        response = sampled_response(a.sampled_open_loop, crossing["frequency_rad_s"])
        assert response.real < 0 and response.imag == pytest.approx(0.0, abs=1e-6 * abs(response))
        assert 1.0 / abs(response) == pytest.approx(crossing["gain_margin"], rel=1e-6)


def test_scipys_step_of_the_sampled_loop_is_analyzes_prediction():
    a = gearsim.analyze("scenes/servo_pid.yaml")
    t_pred, y_pred = a.predicted_step_response
    t, (y,) = scipy.signal.dstep(a.sampled_loop, n=len(t_pred))
    y = y[:, 0] * a.step_size
    assert np.array_equal(t, t_pred)
    assert np.max(np.abs(y - y_pred)) <= 1e-12 * a.step_size
    # Measured as a run measures a step (sim/run/metrics.h): overshoot past the final reference
    # in % of the step, settling the last instant outside the band, rise 10-90 %.
    p = a.predicted_step
    assert 100 * (y.max() - a.step_size) / a.step_size == pytest.approx(p["overshoot_pct"], rel=1e-9)
    band = p["band_fraction"] * a.step_size
    outside = np.nonzero(np.abs(y - a.step_size) > band)[0]
    assert t[outside[-1]] == pytest.approx(p["settling_time_s"], abs=1e-12)
    rise = t[np.argmax(y >= 0.9 * a.step_size)] - t[np.argmax(y >= 0.1 * a.step_size)]
    assert rise == pytest.approx(p["rise_time_s"], abs=a.period_s)


def test_design_is_the_cli_design(tmp_path):
    done = cli("design", "pid", "scenes/servo_pid.yaml", "--settling-time", 0.25, "--overshoot", 4,
               "--retune", "9,10,4.5", "--write-scene", tmp_path / "cli.yaml")
    d = gearsim.design("scenes/servo_pid.yaml", "pid", settling_time_s=0.25, overshoot_pct=4,
                       retune_kp=9, retune_ki=10, retune_kd=4.5)
    assert d.write(tmp_path / "py.yaml").read_bytes() == (tmp_path / "cli.yaml").read_bytes()
    assert done.stdout.startswith(d.report)
    place = gearsim.design("scenes/servo_feedforward.yaml", "place")  # the CLI's defaults
    assert place.scene_yaml == gearsim.design("scenes/servo_feedforward.yaml", "place",
                                              settling_time_s=0.15, overshoot_pct=10).scene_yaml
    with pytest.raises(gearsim.ConfigError) as refused:
        gearsim.design("scenes/servo_pid.yaml", "pid", settling_time_s=-1)
    assert (refused.value.location, refused.value.key, refused.value.file) == (
        "settling_time_s=-1", "settling_time_s", None)
    with pytest.raises(TypeError, match="'settling_time'; expected one of alpha, damping"):
        gearsim.design("scenes/servo_pid.yaml", "pid", settling_time=0.3)
    with pytest.raises(gearsim.ConfigError, match="kind=pi: kind: expected pid, place or integral"):
        gearsim.design("scenes/servo_pid.yaml", "pi")


def test_tune_is_the_cli_tune(tmp_path):
    cli("design", "tune", "scenes/servo_pid.yaml", "--searches", 2, "--scan", 64,
        "--write-scene", tmp_path / "cli.yaml")
    t = gearsim.tune("scenes/servo_pid.yaml", searches=2, scan_points=64)
    assert t.write(tmp_path / "py.yaml").read_bytes() == (tmp_path / "cli.yaml").read_bytes()
    assert t.met and t.trade_off is None
    assert set(t.parameters) == {"kp", "ki", "kd", "derivative_filter_s", "back_calculation_gain"}
    run = t.run()
    assert run.passed
    report, passed = t.verify(play_deg=0)
    assert passed and "tuned" in report
    with pytest.raises(gearsim.ConfigError) as refused:
        gearsim.tune("scenes/servo_pid.yaml", searches=0)
    assert (refused.value.location, refused.value.key) == ("searches=0", "searches")


@heavy
def test_study_is_the_cli_study_and_writes_to_a_temporary_folder(tmp_path):
    arguments = ["--play-deg", "0:1:1", "--set", "simulation.duration_s=3", "--window-s", 1,
                 "--max-cycle-deg", 1, "-j", 2]
    cli("study", "backlash", "scenes/servo_integral.yaml", *arguments, "--out", tmp_path / "cli")
    s = gearsim.study("scenes/servo_integral.yaml", play_deg=[0, 1],  # the CLI's 0:1:1 as a list
                      set={"simulation.duration_s": 3}, window_s=1, max_cycle_deg=1, jobs=2)
    assert s.out.parent == TEMP and s.out.name.startswith("gearsim_study_")
    assert (s.out / "summary.csv").read_bytes() == (tmp_path / "cli" / "summary.csv").read_bytes()
    cli_report = (tmp_path / "cli" / "report.md").read_text().split("\n", 3)[3]
    assert s.report.split("\n", 3)[3] == cli_report  # all but the "Made by" line
    assert s.report.splitlines()[2].startswith(
        "Made by `gearsim.study(['scenes/servo_integral.yaml'], play_deg=[0, 1]")
    assert len(s.summary) == 2 and s.swept_key == "plant.meshes.motor_load.backlash_deg"
    assert len(s.tolerances) == 1 and s.tolerances[0].startswith("servo_integral: play up to")
    with pytest.raises(gearsim.ConfigError, match="give one swept quantity"):
        gearsim.study("scenes/servo_pid.yaml", play_deg="0:1:1", thinning_mm="0:0.01:0.01")


def test_a_refused_batch_or_study_leaves_no_temporary_folder(tmp_path):
    before = set(TEMP.glob("gearsim_batch_*")) | set(TEMP.glob("gearsim_study_*"))
    bad = tmp_path / "bad.sweep.yaml"
    bad.write_text("base: nowhere.yaml\naxes: []\n")
    with pytest.raises(gearsim.ConfigError):
        gearsim.batch(bad, jobs=1)
    with pytest.raises(gearsim.ConfigError):
        gearsim.study("scenes/maglev_cascade.yaml", play_deg="0:1:1", jobs=1)  # not a servo
    with pytest.raises(gearsim.ConfigError) as refused:  # the wheel is not the mesh's
        gearsim.study("scenes/servo_pid_teeth.yaml", runout_mm="0:0.02:0.02", wheels=["sensor"])
    assert refused.value.key == "wheels"
    after = set(TEMP.glob("gearsim_batch_*")) | set(TEMP.glob("gearsim_study_*"))
    assert after == before


def test_batch_writes_to_a_temporary_folder_unless_told(tmp_path):
    sweep = tmp_path / "short.sweep.yaml"
    sweep.write_text(f"base: {Path.cwd()}/scenes/servo_pid.yaml\n"
                     "axes:\n  - {key: simulation.duration_s, values: [1.5]}\n"
                     "  - {key: reference.amplitude_deg, values: [10, 50]}\n")
    result = gearsim.batch(sweep, jobs=2)
    assert result.out.parent == TEMP and result.out.name.startswith("gearsim_batch_")
    assert (result.out / "summary.csv").exists() and len(result.summary) == result.counts["total"]
    assert not Path("out/batch/summary.csv").exists() or Path("out/batch").stat().st_mtime < (
        result.out / "summary.csv").stat().st_mtime


def test_a_video_and_a_plot_are_the_clis(tmp_path):
    scene = "scenes/servo_pid_backlash.yaml"
    cli("run", scene, "--out", tmp_path / "cli", "--quiet", "--video", tmp_path / "cli.mp4",
        "--size", "160x96", "--video-window", "1:1.05", "--slow-motion", 10, "--fps", 20)
    r = gearsim.run(scene, out=tmp_path / "py", video=tmp_path / "py.mp4", size=(160, 96),
                    window=(1, 1.05), slow_motion=10, fps=20)
    assert (tmp_path / "py.mp4").read_bytes() == (tmp_path / "cli.mp4").read_bytes()
    cli("plot", tmp_path / "cli", "--time", "1:1.4", "--label", "run")
    p = r.plot(time=(1, 1.4), label="run")
    script = p.script.read_text().replace(str(tmp_path / "py"), "DIR")
    assert script == (tmp_path / "cli" / "plot.gp").read_text().replace(str(tmp_path / "cli"), "DIR")
    assert p.problem == "" and p.png.exists() and "motor_load: contact" in p.panels
    with pytest.raises(gearsim.ConfigError, match="fps=0: fps: expected 1..240, got 0"):
        gearsim.run(scene, video=tmp_path / "x.mp4", fps=0)
    with pytest.raises(gearsim.ConfigError, match="window=\\(3, 9\\): window: 3:9 s must lie"):
        gearsim.run(scene, video=tmp_path / "x.mp4", window=(3, 9))
    with pytest.raises(gearsim.ConfigError, match="camera=side: camera: expected front, top or iso"):
        gearsim.run(scene, video=tmp_path / "x.mp4", camera="side")
    with pytest.raises(gearsim.ConfigError, match="draws the pictures of video= or frames="):
        gearsim.run(scene, slow_motion=10)
    assert not (tmp_path / "x.mp4").exists()


@heavy
def test_the_tour_in_docs_runs_and_scipy_agrees_with_analyze():
    done = subprocess.run([sys.executable, "docs/examples/python_tour.py"], capture_output=True,
                          text=True, timeout=600)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert lines[0].startswith("PID by the frequency method on scenes/servo_pid.yaml")
    assert any(line.startswith("tuned: every spec met") for line in lines)
    scipy_line = next(line for line in lines if line.startswith("overshoot from scipy"))
    ours, theirs = [float(w) for w in scipy_line.replace("%", "").split() if w[0].isdigit()]
    assert ours == theirs
    assert any(line.startswith("servo_pid_tuned: play up to") for line in lines)
