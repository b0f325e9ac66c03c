# Sourced by the figure scripts: `ran gearsim ...` succeeds when gearsim ran to the end, that is
# exit 0, or 1 (a spec failed: its results are written all the same; sim/core/exit_codes.h).
ran() {
  local code=0
  "$@" || code=$?
  [[ "$code" == 0 || "$code" == 1 ]] || { echo "$1 exited $code: $*" >&2; return "$code"; }
}
