#!/usr/bin/env python3
"""Remakes the figures that README.md and docs/ show, from the commands that make them, and checks
that each document still shows what the command prints now.

    scripts/doc_figures.py GEARSIM [--print] [--only DOCUMENT]
    scripts/doc_figures.py --documents     (the documents that show figures, for CMake)

Each figure is a command and a function from its output to the text the document must contain
verbatim (up to line breaks and runs of spaces). Exit 0 when every figure is shown as made; 1
naming each stale one (the document's text and the fresh one); --print writes the fresh texts
instead; --only checks one document's figures. Run from the repository's root by the ctests
DocFigures.<document>.

The backlash study (13 minutes) is checked on its first four plays, run again, against the
summary.csv that scripts/backlash_study.sh made, and the study's tables and sentences are
remade from that summary.csv, its tolerance.csv and its map files. Figures that measure this
machine (wall times, instruction counts, install sizes) cannot be remade to the digit and are
not checked: each stands beside the command and the date that made it."""

import csv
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


def metrics_of(gearsim, *args):
    with tempfile.TemporaryDirectory() as work:
        run(gearsim, "run", *args, "--out", work + "/run", "-q")
        return json.loads(Path(work, "run", "metrics.json").read_text())


def maglev_runs(gearsim):
    """The maglev runs that docs/analysis.md sets beside the linear model's predictions."""
    scene = "scenes/maglev_cascade.yaml"
    small = metrics_of(gearsim, scene, "--set", "reference.amplitude_mm=0.00005")
    step = metrics_of(gearsim, scene)
    tone = "disturbance={type: sine, volts: 0.6, frequency_Hz: 50, start_s: 0}"
    noise = "plant.sensor={noise: sine, level_mm: 0.01, frequency_Hz: 1500}"
    longer = ["--set", "simulation.duration_s=0.5", "--set", "metrics.late_window_s=0.2"]
    d = metrics_of(gearsim, scene, "--set", tone, *longer)["disturbance_attenuation"]
    n = metrics_of(gearsim, scene, "--set", noise, *longer)["noise_attenuation"]
    n_short = metrics_of(gearsim, scene, "--set", noise)["noise_attenuation"]
    return [f"a 0.05 um step in the simulation shows ({small['overshoot_pct']:.2f} %, "
            f"{1e3 * small['settling_time_s']:.1f} ms)",
            f"and overshoots {step['overshoot_pct']:.1f} %",
            f"measure {d:.4g} m/V and {n:.4g}",
            f"late window: {n_short:.1e})"]


def lab_tables(gearsim):
    with tempfile.TemporaryDirectory() as work:
        out = Path(work) / "lab_tables.md"
        subprocess.run(["bash", "scripts/lab_tables.sh", str(out)], check=True,
                       env={"GEARSIM": gearsim, "PATH": "/usr/bin:/bin"}, capture_output=True)
        return out.read_text()


def fmt_g(value, digits):
    return f"{float(value):.{digits}g}"


def study_rows(path="docs/backlash_study/summary.csv"):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pct(value):
    return f"{100 * float(value):+.2f} %"


def study_table(gearsim):
    """The study's table at 0, 0.5, 1 and 2 deg, from the summary.csv scripts/backlash_study.sh made."""
    lines = ["| controller | play (deg) | t_s (s) | overshoot (%) | cycle as run (first harmonic @ f) "
             "| cycle after the kick | simulated cycle (pp, period) | exact map (pp, period) "
             "| map error (pp, period) | DF prediction |",
             "|---|---|---|---|---|---|---|---|---|---|"]

    def cycle(r, prefix):
        if r[prefix + "cycle"] != "limit cycle":
            return r[prefix + "cycle"]
        return (f"{fmt_g(r[prefix + 'cycle_first_harmonic_deg'], 3)} deg @ "
                f"{fmt_g(r[prefix + 'cycle_frequency_Hz'], 3)} Hz")

    for r in study_rows():
        if r["play_deg"] not in ("0", "0.5", "1", "2"):
            continue
        settled = r["settling_time_s"] if r["settling_time_s"] not in ("", "never") else "never"
        if r["kicked_cycle"] == "limit cycle":
            simulated = f"{fmt_g(r['kicked_cycle_pp_deg'], 5)} deg, {fmt_g(r['kicked_cycle_period_s'], 5)} s"
        else:
            simulated = "none"
        if r["predicted_pp_deg"]:
            locked = r["predicted_cycle"].replace(" control periods", " T").replace(" (invariant curve)", "")
            exact = f"{fmt_g(r['predicted_pp_deg'], 5)} deg, {fmt_g(r['predicted_period_s'], 5)} s ({locked})"
            error = f"{pct(r['predicted_pp_error'])}, {pct(r['predicted_period_error'])}"
        else:
            exact, error = "none", "-"
        if r["df_frequency_Hz"]:
            df = f"{fmt_g(r['df_first_harmonic_deg'], 3)} deg @ {fmt_g(r['df_frequency_Hz'], 3)} Hz"
        else:
            df = "none"
        lines.append(f"| {r['controller']} | {r['play_deg']} | {settled} | "
                     f"{float(r['overshoot_pct']):.2f} | {cycle(r, '')} | {cycle(r, 'kicked_')} | "
                     f"{simulated} | {exact} | {error} | {df} |")
    return "\n".join(lines)


def study_map_accuracy(gearsim):
    rows = [r for r in study_rows() if r["predicted_pp_error"]]
    period = max(abs(float(r["predicted_period_error"])) for r in rows)
    pp = max(abs(float(r["predicted_pp_error"])) for r in rows)
    return (f"**The exact map predicts every cycle of the study: the period to\n"
            f"{100 * period:.2f} % (the two locked ones to the control period), the peak to peak "
            f"within {100 * pp:.2f} %**")


def study_df_accuracy(gearsim):
    rows = [r for r in study_rows() if r["df_frequency_error"]]
    harmonic = [abs(float(r["df_first_harmonic_error"])) for r in rows]
    frequency = [1 + float(r["df_frequency_error"]) for r in rows]
    return (f"**The describing function gets the first harmonics within "
            f"{100 * min(harmonic):.0f}-{100 * max(harmonic):.0f} % but the frequencies "
            f"{min(frequency):.1f} to {max(frequency):.1f}\ntimes too high")


def tolerance_table(gearsim):
    with open("docs/backlash_study/tolerance.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    bound = rows[0]["max_cycle_pp_deg"]
    lines = [f"| controller | largest play for a cycle below {bound} deg pp | map there "
             f"| Bullet there (dt 1e-4 s) |", "|---|---|---|---|"]
    for r in rows:
        off = float(r["confirmed_pp_deg"]) / float(r["predicted_pp_deg"]) - 1
        side = "below the bound" if r["run_below_bound"] == "true" else "above the bound"
        lines.append(f"| {r['controller']} | {fmt_g(r['largest_play_deg'], 5)} deg | "
                     f"{r['predicted_pp_deg']} deg | {r['confirmed_pp_deg']} deg "
                     f"({pct(off)}, {side}) |")
    return "\n".join(lines)


def short_study(gearsim):
    """The study's first four plays, run now: each row as docs/backlash_study/summary.csv has it
    (a point's kick depends on its place in the sweep, so the same places give the same rows)."""
    with tempfile.TemporaryDirectory() as work:
        subprocess.run([gearsim, "study", "backlash", "--controllers", "pid,feedforward,integral",
                        "--play-deg", "0:0.3:0.1", "--out", work + "/study", "-q"],
                       capture_output=True)
        lines = Path(work, "study", "summary.csv").read_text().splitlines()
    return lines[1:]


def rule_table(gearsim):
    rules = [("forward_euler", "forward Euler (Simulink's default, the lab scenes')"),
             ("backward_euler", "backward Euler"), ("tustin", "Tustin")]
    lines = ["| rule (D term and integrator) | e = 0 | e = 0.5 |", "|---|---|---|"]
    kicks_on_cycle = set()
    for rule, name in rules:
        cells = []
        for e in ("0", "0.5"):
            a = json.loads(run(gearsim, "analyze", "scenes/servo_pid_backlash.yaml", "--json",
                               "--set", f"controller.derivative_discretization={rule}",
                               "--set", f"controller.integrator_discretization={rule}",
                               "--set", f"plant.meshes.motor_load={{backlash_deg: 1, law: dead_zone, "
                                        f"restitution: {e}}}")[0])
            c = a["hunting_cycles"][0]
            kicks_on_cycle.add(all(k["ends"] == 0 for k in a["hunting_map"]["kick_scan"]))
            if c["locked"]:
                cells.append(f"locked at {c['period_control_steps']} T, {c['pp_deg']:.4g} deg")
            else:
                cells.append(f"not locked, {c['period_s']:.5g} s, {c['pp_deg']:.4g} deg")
        lines.append(f"| {name} | {cells[0]} | {cells[1]} |")
    if kicks_on_cycle != {True}:
        lines.append("(a kick of the scan ends elsewhere than the first cycle)")
    return "\n".join(lines)


def state_feedback_claims(gearsim):
    """The integral design over r, d and the model errors; feedforward's settling without d."""
    settling, overshoot, error = [], [], []
    for scene in ("servo_integral", "servo_integral_a110", "servo_integral_a120"):
        for r in (10, 50, 120):
            for d in (0.2, -0.2):
                m = metrics_of(gearsim, f"scenes/{scene}.yaml", "--set", f"reference.amplitude_deg={r}",
                               "--set", f"disturbance.volts={d}")
                settling.append(m["settling_time_s"])
                overshoot.append(m["overshoot_pct"])
                error.append(abs(m["steady_state_error_deg"]))
    feedforward = metrics_of(gearsim, "scenes/servo_feedforward.yaml", "--set", "disturbance.volts=0")
    zero = "zero steady-state error" if max(error) == 0 else f"steady-state error up to {max(error):.3g} deg"
    return [f"(settling {min(settling):.3f}-{max(settling):.3f} s, overshoot {min(overshoot):.2f}-"
            f"{max(overshoot):.2f} %, {zero})",
            f"even without d its dominant pair settles in {feedforward['settling_time_s']:.3f} s"]


class Tuned:
    """What `design tune --verify` printed: the targets (the loop as it runs) and the Bullet runs."""

    def __init__(self, gearsim, *args):
        done = subprocess.run([gearsim, "design", "tune", *args, "--verify"], capture_output=True,
                              text=True)
        self.exit_code, self.lines = done.returncode, done.stdout.splitlines()
        self.parameters, self.targets, self.runs, section = {}, {}, {}, None
        for line in self.lines:
            words = line.split()
            if not line.startswith(" "):
                section = line if section != "verify" or line.startswith("verdict") else section
                if line.startswith("verify"):
                    section = "verify"
                if section == "verify" and not line.startswith("verify"):
                    run_name = line
                continue
            if section.startswith("parameters") and "->" in words:
                self.parameters[words[0]] = (words[1], words[3])
            elif section.startswith("targets"):
                self.targets[words[0]] = words
            elif section == "verify" and not words[0].startswith("--") and words[0] != "scene's":
                self.runs.setdefault(run_name, {})[words[0]] = words[1:]
        self.evaluations = next(l for l in self.lines if l.startswith("search")).split("; ")[1].split()[0]

    def line(self, start):
        return next(l for l in self.lines if l.startswith(start))

    def run(self, start):
        return next(v for k, v in self.runs.items() if k.startswith(start))


def maglev_tune_table(gearsim):
    exam = Tuned(gearsim, "scenes/maglev_cascade.yaml")
    rolloff = Tuned(gearsim, "scenes/maglev_cascade.yaml", "--structure", "cascade:1/3,2/2")
    g = fmt_g
    rows = ["| the exam's specs (maglev) | the exam's cascade | tuned, the exam's structure "
            "| tuned, two more poles on C1 | limit |", "|---|---|---|---|---|"]

    def both(t, key, column, unit):
        return f"{t.targets[key][column]} / {t.run('step')[key][column - 1]}{unit}"

    def band(t, key, prefix, unit):
        at = " ".join(t.targets[key][-2:]).strip("()")
        return f"{g(t.run(prefix)[key][1], 3)}{unit} ({at})"

    def limit(key):
        return exam.targets[key][4]

    rows.append(f"| settling (2 %), loop as it runs / Bullet | {both(exam, 'settling_time_s', 1, ' s')} | "
                f"{both(exam, 'settling_time_s', 2, ' s')} | {both(rolloff, 'settling_time_s', 2, ' s')} | "
                f"{limit('settling_time_s')} s |")
    rows.append(f"| overshoot | {both(exam, 'overshoot_pct', 1, ' %')} | {both(exam, 'overshoot_pct', 2, ' %')} | "
                f"{both(rolloff, 'overshoot_pct', 2, ' %')} | {limit('overshoot_pct')} % |")
    rows.append(f"| input sine below 50 Hz, worst (Bullet) | "
                f"{g(exam.targets['disturbance_attenuation'][1], 3)} m/V (loop as it runs) | "
                f"{band(exam, 'disturbance_attenuation', 'input sine', ' m/V')} | "
                f"{band(rolloff, 'disturbance_attenuation', 'input sine', ' m/V')} | "
                f"{limit('disturbance_attenuation')} m/V |")
    rows.append(f"| sensor noise above 1.5 kHz, worst (Bullet) | {g(exam.targets['noise_attenuation'][1], 3)} "
                f"(loop as it runs) | {band(exam, 'noise_attenuation', 'sensor sine', '')} | "
                f"{band(rolloff, 'noise_attenuation', 'sensor sine', '')} | {limit('noise_attenuation')} |")
    d = "distance_from_-1"
    rows.append(f"| distance of L(e^jwT) from -1 | {g(exam.targets[d][1], 3)} | {g(exam.targets[d][2], 3)} | "
                f"{g(rolloff.targets[d][2], 3)} | >= {exam.targets[d][4]} |")
    binding = exam.line("binding").split()[1].rstrip(":")
    last = rolloff.line("verdict")
    rows.append(f"| verdict (exit code) | | `{binding}` binds: without it the rest are met ({exam.exit_code}) | "
                f"{'**every spec PASS in Bullet**' if 'meets every spec' in last else last} "
                f"({rolloff.exit_code}) | |")
    return [("\n".join(rows)), f"({exam.evaluations} and {rolloff.evaluations} loop\nevaluations"]


def servo_tune_table(gearsim):
    tuned = Tuned(gearsim, "scenes/servo_pid.yaml")
    g, p = fmt_g, tuned.parameters
    step, play = tuned.runs["step"], tuned.run("step with 1 deg")
    targets = tuned.targets
    hunting = " ".join(play["hunting"]).split("(")[0].strip()
    rests = "at rest"
    scene_hunts, tuned_hunts = ((rests, hunting[len(rests):].strip()) if hunting.startswith(rests)
                                else (hunting, ""))

    def pid(i):
        return (f"{g(p['kp'][i], 4)}, {g(p['ki'][i], 4)}, {g(p['kd'][i], 4)}, "
                f"{g(p['derivative_filter_s'][i], 3)} s, {g(p['back_calculation_gain'][i], 3)}")

    rows = ["| servo, the lab's specs | the lab's PID | tuned PID | limit |", "|---|---|---|---|",
            f"| kp, ki, kd, tau_L, Ka | {pid(0)} | {pid(1)} | |",
            f"| settling (1 %), overshoot | {step['settling_time_s'][0]} s, {step['overshoot_pct'][0]} % | "
            f"{step['settling_time_s'][1]} s, {step['overshoot_pct'][1]} % | "
            f"{step['settling_time_s'][3]} s, {step['overshoot_pct'][3]} % |",
            f"| control energy (unsaturated u^2), time saturated | {g(step['control_energy_V2_s'][0], 3)} V^2 s, "
            f"{1e3 * float(step['saturation_time_s'][0]):g} ms | {g(step['control_energy_V2_s'][1], 3)} V^2 s, "
            f"{1e3 * float(step['saturation_time_s'][1]):g} ms | |",
            f"| distance from -1 | {g(targets['distance_from_-1'][1], 3)} | {g(targets['distance_from_-1'][2], 3)} | "
            f">= {targets['distance_from_-1'][4]} |",
            f"| with 1 deg of motor-load play | settles in {play['settling_time_s'][0]} s, then "
            f"{scene_hunts} | never settles: hunts {' peak to peak every '.join(tuned_hunts.split(', '))} | |"]
    return "\n".join(rows)


def teeth_study(gearsim, *args):
    with tempfile.TemporaryDirectory() as work:
        out, _ = run(gearsim, "study", "backlash", "scenes/servo_pid_teeth.yaml", "--centre-error-mm",
                     "-0.02:0.04:0.02", *args, "--out", work + "/study")
        return out, Path(work, "study", "report.md").read_text()


def teeth_centre_table(gearsim):
    _, report = teeth_study(gearsim, "--set", "simulation.duration_s=2.5", "--window-s", "1", "-q")
    lines = ["| centre-distance error (mm) | play (deg) | cycle after the kick |", "|---|---|---|"]
    header = "| centre-distance error (mm) | play (deg) |"
    rows = report[report.index(header):].splitlines()[2:]
    for row in rows:
        if not row.startswith("|"):
            break
        cells = [c.strip() for c in row.strip("|").split("|")]
        lines.append(f"| {cells[0]} | {cells[1]} | {cells[6]} |")
    return "\n".join(lines)


def teeth_tolerance(gearsim):
    out, _ = teeth_study(gearsim, "--set", "simulation.duration_s=4", "--window-s", "1.5",
                         "--max-cycle-deg", "0.8")
    line = next(l for l in out.splitlines() if l.startswith("tolerance"))
    return f'"{line.split(": ", 1)[1].replace("**", "")}"'


def teeth_table(gearsim):
    with tempfile.TemporaryDirectory() as work:
        subprocess.run(["bash", "scripts/teeth_figures.sh", str(Path(gearsim).parent), work],
                       check=True, capture_output=True)
        text = Path(work, "cross_validation.md").read_text()
    return "\n".join(line for line in text.splitlines() if line.startswith("|"))


def teeth_summary(gearsim):
    with tempfile.TemporaryDirectory() as work:
        out, _ = run(gearsim, "run", "scenes/servo_pid_teeth.yaml", "--out", work + "/run")
    return next(line for line in out.splitlines() if line.startswith("teeth "))


def hostile_counts(gearsim):
    """The hostile corpus's and the analyze variants' tallies, as their tests print them."""
    tests = Path(gearsim).parent / "tests"
    printed = ""
    for binary, pattern in (("cli_test", "HostileCorpus*"),
                            ("analysis_test", "*AnalyzeVariantsTest.TheSceneAndItsCommonVariants*")):
        printed += subprocess.run([str(tests / binary), f"--gtest_filter={pattern}"],
                                  capture_output=True, text=True).stdout
    tally = {}
    for line in printed.splitlines():
        if ": " in line and line.endswith("diverged") and " inputs, " in line:
            name, counts = line.split(": ", 1)
            tally[name] = [int(part.split()[0]) for part in counts.split(", ")]
    analysed = sum(int(line.split("analysed ")[1].split()[0]) for line in printed.splitlines()
                   if ": analysed " in line)
    corpus = [v for k, v in tally.items() if k != "numeric options"]
    inputs, refused, ran, diverged = (sum(v[i] for v in corpus) for i in range(4))
    return [f"generates {inputs} hostile inputs",
            f"{tally['malformed files'][0]} malformed files of every kind the review found, "
            f"{tally['malformed sweeps'][0]} malformed sweeps and {tally['hostile command lines'][0]} "
            f"hostile command lines",
            f"Each is refused with its location ({refused} are), or it runs sanely ({ran} runs, all "
            f"with finite metrics, and {diverged} that diverges, exit 3)",
            f"every numeric option of every command `inf`, `nan`, `-inf`, `1e300` and `-1e300` "
            f"({tally['numeric options'][0]} command lines, {tally['numeric options'][1]} refused)",
            f"with its common variants ({analysed} combinations)"]


def python_prints(gearsim):
    python = Path(gearsim).parent / "python"
    done = subprocess.run(["python3", "-c", "import gearsim; r = gearsim.run('scenes/servo_pid.yaml'); "
                           "print(r.metrics['settling_time_s'])"], capture_output=True, text=True,
                          env={"PYTHONPATH": str(python), "PATH": "/usr/bin:/bin"}, check=True)
    return f"prints `{done.stdout.strip()}`"


def map_paragraph(gearsim):
    """What the study's maps say at 2 deg of play, from the .dat files the study wrote."""
    def at_2(kind, controller):
        with open(f"docs/backlash_study/plots/map_{kind}_{controller}.dat") as f:
            cells = [line.split() for line in f if line.strip() and not line.startswith("#")]
        return [(float(x), float(v)) for play, x, v in cells if float(play) == 2 and v != "?"]

    def deg(v):
        return f"{v:.4g}"

    pid, ff, integral = (at_2("gain", c) for c in ("servo_pid", "servo_feedforward", "servo_integral"))
    big, small = max(pid, key=lambda c: c[1]), min(pid, key=lambda c: c[1])
    e = [at_2("restitution", c) for c in ("servo_pid", "servo_feedforward", "servo_integral")]
    return (f"At 2 deg of play the PID's cycle is largest at g = {big[0]:g} ({deg(big[1])} deg) and "
            f"smallest near g = {small[0]:g} ({deg(small[1])} deg), the feedforward loop's grows with "
            f"the gain ({deg(ff[0][1])} to {deg(ff[-1][1])} deg), the integral loop's shrinks "
            f"({deg(integral[0][1])} to {deg(integral[-1][1])} deg); restitution shrinks all three "
            f"(at e = {e[0][-1][0]:g}: {', '.join(deg(m[-1][1]) for m in e)} deg against "
            f"{', '.join(deg(m[0][1]) for m in e)} deg plastic).")


FIGURES = [
    ("README.md", "the error example", bad_scene_example),
    ("README.md", "what the Python one-liner prints", python_prints),
    ("docs/analysis.md", "analyze: servo_pid.yaml", servo_pid_row),
    ("docs/analysis.md", "analyze: maglev_cascade.yaml", maglev_row),
    ("docs/hostile_input.md", "the hostile corpus's tallies (its tests' printout)", hostile_counts),
    ("docs/analysis.md", "the maglev runs beside the predictions", maglev_runs),
    ("docs/lab_tables.md", "the lab's tables (scripts/lab_tables.sh)", lab_tables),
    ("docs/design.md", "the state-feedback designs' runs", state_feedback_claims),
    ("docs/design.md", "the maglev's tuned controllers (design tune --verify)", maglev_tune_table),
    ("docs/design.md", "the servo's tuned PID (design tune --verify)", servo_tune_table),
    ("docs/teeth/cross_validation.md", "teeth against dead zone (scripts/teeth_figures.sh)", teeth_table),
    ("docs/teeth.md", "the teeth line of the run's summary", teeth_summary),
    ("docs/teeth.md", "teeth against dead zone (scripts/teeth_figures.sh)", teeth_table),
    ("docs/backlash_study/summary.csv", "the study's first four plays, run again", short_study),
    ("docs/backlash_study.md", "the study's table (from its summary.csv)", study_table),
    ("docs/backlash_study.md", "the exact map's accuracy (from summary.csv)", study_map_accuracy),
    ("docs/backlash_study.md", "the describing function's accuracy (from summary.csv)", study_df_accuracy),
    ("docs/backlash_study.md", "the tolerance answer (from tolerance.csv)", tolerance_table),
    ("docs/backlash_study.md", "a centre-distance sweep of the teeth", teeth_centre_table),
    ("docs/backlash_study.md", "the teeth's tolerance answer", teeth_tolerance),
    ("docs/backlash_study.md", "the difference rules (analyze --json)", rule_table),
    ("docs/backlash_study.md", "the maps at 2 deg (from the study's .dat files)", map_paragraph),
]


def main():
    if sys.argv[1:] == ["--documents"]:  # for CMake: one test per document
        print(";".join(dict.fromkeys(document for document, _, _ in FIGURES)))
        return
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    gearsim, show = sys.argv[1], "--print" in sys.argv[2:]
    only = sys.argv[sys.argv.index("--only") + 1] if "--only" in sys.argv else None
    figures = [f for f in FIGURES if only is None or f[0] == only]
    if not figures:
        sys.exit(f"no figure is shown in {only}")
    stale = 0
    for document, name, make in figures:
        made = make(gearsim)
        pieces = made if isinstance(made, list) else [made]
        text = "\n".join(pieces)
        shown = " ".join(Path(document).read_text().split())
        if show:
            print(f"== {document}: {name}\n{text}\n")
        elif not pieces or any(" ".join(piece.split()) not in shown for piece in pieces):
            stale += 1
            print(f"STALE {document}: {name}; the command now gives:\n{text}\n")
        else:
            print(f"ok    {document}: {name}")
    if stale:
        print(f"{stale} of {len(figures)} figures differ from what their command makes")
    sys.exit(1 if stale else 0)


if __name__ == "__main__":
    main()
