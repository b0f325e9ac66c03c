"""The load's hunting cycle in a run folder: peak-to-peak (deg) and period (s) of the load-gear
angle after a start time, the period as the mean time between upward crossings of the mean. Used
by scripts/teeth_figures.sh and bench/tooth_contact_settings.sh (the C++ detector for reports is
sim/study/limit_cycle.h; this is the same measure for two shell scripts)."""
import csv
import math


def hunting_cycle(run_dir, start_s=3.5):
    rows = list(csv.DictReader(open(f"{run_dir}/timeseries.csv")))
    samples = [(float(r["t_s"]), math.degrees(float(r["load_gear.angle_rad"])))
               for r in rows if float(r["t_s"]) >= start_s]
    y = [angle for _, angle in samples]
    mean = sum(y) / len(y)
    up = [samples[i][0] for i in range(1, len(samples))
          if samples[i - 1][1] < mean <= samples[i][1]]
    return max(y) - min(y), (up[-1] - up[0]) / (len(up) - 1)
