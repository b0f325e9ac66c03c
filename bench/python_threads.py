"""Python threads running scenes in parallel (the GIL released during a run), against the
yardstick of the same runs as gearsim processes, one after another and two at a time, in the
same script. Prints both speed-ups and their ratio (1.0: threads scale as processes do).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads.py [BUILD_DIR] [RUNS]
"""

import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import gearsim

build = Path(sys.argv[1] if len(sys.argv) > 1 else "build")
runs = int(sys.argv[2]) if len(sys.argv) > 2 else 12
scene = "scenes/servo_pid_backlash.yaml"
points = [{"plant.meshes.motor_load.backlash_deg": 0.1 * i} for i in range(runs)]


def timed(work):
    start = time.perf_counter()
    work()
    return time.perf_counter() - start


def in_threads(count):
    with ThreadPoolExecutor(count) as pool:
        list(pool.map(lambda p: gearsim.run(scene, set=p), points))


def cli(point):
    key, value = next(iter(point.items()))
    return subprocess.run([build / "gearsim", "run", scene, "--quiet", "--out", "/tmp/gearsim_py",
                           "--set", f"{key}={value}"], check=True)


def in_processes(count):
    with ThreadPoolExecutor(count) as pool:  # each thread waits on one gearsim process
        list(pool.map(cli, points))


best = {}
for name, work in [("threads 1", lambda: in_threads(1)), ("threads 2", lambda: in_threads(2)),
                   ("processes 1", lambda: in_processes(1)),
                   ("processes 2", lambda: in_processes(2))]:
    seconds = [timed(work) for _ in range(3)]  # a shared VM only ever slows a run: the best stands
    best[name] = min(seconds)
    print(f"{name:<12} {runs / best[name]:.2f} runs/s (best of {', '.join(f'{s:.2f}' for s in seconds)} s)")
threads = best["threads 1"] / best["threads 2"]
processes = best["processes 1"] / best["processes 2"]
print(f"speed-up of 2 Python threads   {threads:.3f}")
print(f"speed-up of 2 gearsim processes {processes:.3f} (the machine's own, the yardstick)")
print(f"threads / processes            {threads / processes:.3f}")
