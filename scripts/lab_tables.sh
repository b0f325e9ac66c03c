#!/usr/bin/env bash
# The lab's results tables: the PID, feedforward and integral servo scenes over r = 10, 50, 120
# deg and d = +-0.5 V (PID) or +-0.2 V (state feedback), as batches of scenes/lab_tables/, then
# one Markdown table of t_s, overshoot and steady-state error per case.
#   scripts/lab_tables.sh [OUT.md]     (default docs/lab_tables.md; needs build/gearsim)
# The batch folders go beside the table, in OUT.runs/ (resumable: a rerun runs only what is
# missing; *.runs/ is ignored by git).
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
source "$root/scripts/ran.sh"
gearsim=${GEARSIM:-$root/build/gearsim}
out_md=${1:-$root/docs/lab_tables.md}
work="${out_md%.md}.runs"
mkdir -p "$(dirname "$out_md")"
{
  echo "# The lab's results tables"
  echo
  echo "Made by \`scripts/lab_tables.sh\` from \`scenes/lab_tables/*.sweep.yaml\` (gearsim batch)."
  echo "t_s is judged in each scene's band (PID: +-1 % of r; state feedback: +-5 %)."
  for table in pid feedforward integral; do
    ran "$gearsim" batch "$root/scenes/lab_tables/$table.sweep.yaml" --out "$work/$table" >/dev/null 2>&1
    echo
    echo "## servo_$table"
    echo
    echo "| r (deg) | d (V) | t_s (s) | overshoot (%) | e_ss (deg) | specs |"
    echo "|---|---|---|---|---|---|"
    awk -F, 'NR == 1 { for (i = 1; i <= NF; ++i) col[$i] = i; next }
      {
        ts = $col["settling_time_s"] == "" ? "never" : sprintf("%.4f", $col["settling_time_s"])
        printf "| %s | %+g | %s | %.3f | %.4g | %s |\n", $col["reference.amplitude_deg"],
          $col["disturbance.volts"], ts, $col["overshoot_pct"], $col["steady_state_error_deg"],
          $col["status"] == "ok" ? "met" : "not met: " $col["reason"]
      }' "$work/$table/summary.csv"
  done
} > "$out_md.partial"
mv "$out_md.partial" "$out_md"
echo "wrote $out_md"
