#!/usr/bin/env bash
# A one-node Slurm cluster on this machine, for trying the job-array scripts and for the ctest
# SlurmJobArray: its own munged (own key and socket), slurmctld and slurmd, all state in DIR.
#   local_cluster.sh start DIR   # prints the SLURM_CONF to export
#   local_cluster.sh stop DIR
# Needs Debian's slurm-wlm and munge, and root (slurmd launches jobs as their user).
set -euo pipefail
action=${1:?usage: local_cluster.sh start|stop DIR}
dir=$(realpath -m "${2:?usage: local_cluster.sh start|stop DIR}")
conf="$dir/slurm.conf"

# Stops the daemons and waits until they are gone (slurmctld writes its state while it exits).
stop() {
  [[ -f "$conf" ]] && SLURM_CONF="$conf" scontrol shutdown >/dev/null 2>&1 || true
  local pids=()
  for pid_file in "$dir"/run/*.pid; do
    [[ -f "$pid_file" ]] && pids+=("$(cat "$pid_file")")
  done
  ((${#pids[@]})) || return 0
  kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 1 100); do
    kill -0 "${pids[@]}" 2>/dev/null || return 0
    sleep 0.1
  done
  kill -9 "${pids[@]}" 2>/dev/null || true
}

if [[ "$action" == stop ]]; then
  stop
  exit 0
fi
[[ "$action" == start ]] || { echo "usage: local_cluster.sh start|stop DIR" >&2; exit 2; }
for tool in munged slurmctld slurmd sbatch; do
  command -v "$tool" >/dev/null || { echo "local_cluster.sh: $tool not found (apt-get install slurm-wlm munge)" >&2; exit 77; }
done

mkdir -p "$dir"/{munge,state,spool,log,run}
chmod 700 "$dir/munge"
[[ -f "$dir/munge/munge.key" ]] || dd if=/dev/urandom of="$dir/munge/munge.key" bs=1024 count=1 status=none
chmod 600 "$dir/munge/munge.key"
munged --force --key-file="$dir/munge/munge.key" --socket="$dir/munge/socket" \
  --pid-file="$dir/run/munged.pid" --log-file="$dir/log/munged.log" --seed-file="$dir/munge/seed"

host=$(hostname)
port=${GEARSIM_SLURM_PORT:-16817}
cat > "$conf" <<CONF
ClusterName=gearsim
SlurmctldHost=$host
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/run/slurmctld.pid
SlurmdPidFile=$dir/run/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
SlurmctldPort=$port
SlurmdPort=$((port + 1))
# No cgroups in a container: track processes by their parent, no task affinity.
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/builtin
ReturnToService=2
MpiDefault=none
NodeName=$host CPUs=$(nproc) State=UNKNOWN
PartitionName=local Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF="$conf"
slurmctld -f "$conf"
slurmd -f "$conf"
for _ in $(seq 1 60); do
  if sinfo -h -o %T 2>/dev/null | grep -q idle; then
    echo "$conf"
    exit 0
  fi
  sleep 0.5
done
echo "local_cluster.sh: the node did not come up; see $dir/log/" >&2
stop
exit 1
