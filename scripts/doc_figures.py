#!/usr/bin/env python3
"""Remakes figures that README.md and docs/ show, from the commands that make them, and checks
that each document still shows what the command prints now.

    scripts/doc_figures.py GEARSIM [--print]

Each figure is a command and a function from its output to the text the document must contain
verbatim. Exit 0 when every figure is shown as made; 1 naming each stale one (the document's
text and the fresh one); --print writes the fresh texts instead. Run by ctest (DocFigures) from
the repository's root. The slow figures (the backlash study, the teeth cross-validation) are
remade by scripts/backlash_study.sh and scripts/teeth_figures.sh."""

import json
import subprocess
import sys
import tempfile
from pathlib import Path


def run(gearsim, *args):
    """The command's stdout and stderr; exit 0 or 1 (a failed spec) is a result, else an error."""
    done = subprocess.run([gearsim, *args], capture_output=True, text=True)
    if done.returncode not in (0, 1, 2):
        raise RuntimeError(f"gearsim {' '.join(args)} exited {done.returncode}: {done.stderr}")
    return done.stdout, done.stderr


def analyze(gearsim, scene):
    return json.loads(run(gearsim, "analyze", scene, "--json")[0])


def bad_scene_example(gearsim):
    scene = "docs/examples/bad_law.yaml"
    return f"$ gearsim run {scene}\n{run(gearsim, 'run', scene)[1].strip()}"


def servo_pid_row(gearsim):
    a = analyze(gearsim, "scenes/servo_pid.yaml")
    euler = json.loads(run(gearsim, "analyze", "scenes/servo_pid.yaml", "--json", "--set",
                           "simulation.step_scheme=symplectic_euler")[0])

    def worst(analysis):
        n = analysis["numeric_linearization"]
        return 100 * max(n["A_max_relative_difference"], n["B_max_relative_difference"])

    # First order: the numeric A[1][1] is a (1 + a h / 2); h = the physics step, 0.1 ms.
    half_ah = 100 * abs(a["plant"]["A"][1][1]) * 1e-4 / 2
    c, s = a["loop"]["gain_crossovers"][0], a["sampled_loop"]["gain_crossovers"][0]
    gm = a["sampled_loop"]["phase_crossovers"][0]["gain_margin_dB"]
    return (
        f"numeric model = analytic to {worst(a):.3f} %"
        f" (second order with the default `simulation.step_scheme: leapfrog`"
        f"; {worst(euler):.2f} % with `symplectic_euler`, a h / 2 = {half_ah:.2f} % at h = 0.1 ms)"
        f"; PID loop: phase margin "
        f"{c['phase_margin_deg']:.1f} deg at {c['frequency_rad_s']:.1f} rad/s continuous, "
        f"{s['phase_margin_deg']:.2f} deg at {s['frequency_rad_s']:.3f} rad/s sampled, sampled "
        f"gain margin {gm:.1f} dB"
    )


def maglev_row(gearsim):
    a = analyze(gearsim, "scenes/maglev_cascade.yaml")
    poles = ", ".join(f"{p['re']:.5g}" for p in a["open_loop_poles"])
    band = a["inner_loop"]["stable_gain_bands"][0]
    checks = {c["metric"]: c for c in a["specs"]["checks"]}
    bands = a["specs"]["bands"]
    d, n = checks["disturbance_attenuation"], checks["noise_attenuation"]

    def verdict(c, unit=""):
        sign = "<=" if c["passed"] else ">"
        return f"{c['value']:.3g}{unit} ({sign} {c['limit']:g}: {'met' if c['passed'] else 'not met'})"

    return (
        f"poles {poles}; observable from h (rank {a['observability_rank']['h']}) but not from i "
        f"(rank {a['observability_rank']['i']}); velocity feedback cannot stabilize; inner band k "
        f"in [{band['low']:.3g}, {band['high']:.4g}]; the scene's specs on the sampled linear "
        f"loop: overshoot {checks['overshoot_pct']['value']:.1f} % (> 37 %: not met), 2 % "
        f"settling {1e3 * checks['settling_time_s']['value']:.1f} ms (> 30 ms: not met); input "
        f"disturbance over (0, {bands['disturbance_attenuation']['below_Hz']:g}] Hz, worst at "
        f"{bands['disturbance_attenuation']['worst_at_Hz']:.3g} Hz: {verdict(d, ' m/V')}; sensor "
        f"noise from {bands['noise_attenuation']['above_Hz']:g} Hz, worst at "
        f"{bands['noise_attenuation']['worst_at_Hz']:.4g} Hz: {verdict(n)}"
    )


def lab_tables(gearsim):
    with tempfile.TemporaryDirectory() as work:
        out = Path(work) / "lab_tables.md"
        subprocess.run(["bash", "scripts/lab_tables.sh", str(out)], check=True,
                       env={"GEARSIM": gearsim, "PATH": "/usr/bin:/bin"}, capture_output=True)
        return out.read_text()


FIGURES = [
    ("README.md", "the error example", bad_scene_example),
    ("README.md", "analyze: servo_pid.yaml", servo_pid_row),
    ("README.md", "analyze: maglev_cascade.yaml", maglev_row),
    ("docs/lab_tables.md", "the lab's tables (scripts/lab_tables.sh)", lab_tables),
]


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    gearsim, show = sys.argv[1], "--print" in sys.argv[2:]
    stale = 0
    for document, name, make in FIGURES:
        text = make(gearsim)
        if show:
            print(f"== {document}: {name}\n{text}\n")
        elif text not in Path(document).read_text():
            stale += 1
            print(f"STALE {document}: {name}; the command now gives:\n{text}\n")
        else:
            print(f"ok    {document}: {name}")
    if stale:
        print(f"{stale} of {len(FIGURES)} figures differ from what their command makes")
    sys.exit(1 if stale else 0)


if __name__ == "__main__":
    main()
