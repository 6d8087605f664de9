# A throw-away one-node Slurm cluster for tests, sourced by test_*.sh:
# munged, slurmctld and slurmd of Debian's slurm-wlm and munge, everything
# (config, key, state, spool, logs, sockets) in one temporary folder, on
# free non-default ports of 127.0.0.1. start_cluster sets SLURM_CONF for the
# clients; stop_cluster kills the three daemons by their pids. Callers trap
# stop_cluster on EXIT so that the daemons go whatever the outcome.

CLUSTER_DIR=""
CLUSTER_PIDS=()

free_port() {
  /usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# Waits up to $2 seconds for the pid file $1 to appear; prints its pid.
wait_pid_file() {
  local file=$1 limit=$2 i
  for ((i = 0; i < limit * 10; i++)); do
    if [ -s "$file" ]; then cat "$file"; return 0; fi
    sleep 0.1
  done
  return 1
}

start_cluster() {
  for tool in munged slurmctld slurmd sbatch squeue sinfo; do
    command -v "$tool" >/dev/null || { echo "missing $tool: install slurm-wlm and munge (scripts/install-deps.sh)" >&2; return 1; }
  done
  CLUSTER_DIR=$(mktemp -d /tmp/trajfuse-slurm.XXXXXX)
  local d=$CLUSTER_DIR
  mkdir -p "$d/munge" "$d/state" "$d/spool" "$d/log"
  chmod 700 "$d/munge"
  head -c 1024 /dev/urandom > "$d/munge/munge.key"
  chmod 400 "$d/munge/munge.key"
  munged --force --socket="$d/munge/munge.socket" --key-file="$d/munge/munge.key" \
    --pid-file="$d/munge/munged.pid" --log-file="$d/munge/munged.log" --seed-file="$d/munge/munged.seed" || return 1
  CLUSTER_PIDS+=("$(wait_pid_file "$d/munge/munged.pid" 10)") || return 1

  local host ctld_port slurmd_port cpus
  host=$(hostname -s)
  ctld_port=$(free_port)
  slurmd_port=$(free_port)
  cpus=$(nproc)
  cat > "$d/slurm.conf" <<CONF
ClusterName=trajfusetest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$d/munge/munge.socket
StateSaveLocation=$d/state
SlurmdSpoolDir=$d/spool
SlurmctldPidFile=$d/slurmctld.pid
SlurmdPidFile=$d/slurmd.pid
SlurmctldLogFile=$d/log/slurmctld.log
SlurmdLogFile=$d/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
KillWait=5
SlurmctldParameters=enable_configless
NodeName=trajfusenode NodeHostname=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=4000 State=UNKNOWN
PartitionName=test Nodes=trajfusenode Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$d/slurm.conf
  slurmctld -i -f "$d/slurm.conf" || return 1
  CLUSTER_PIDS+=("$(wait_pid_file "$d/slurmctld.pid" 20)") || return 1
  slurmd -N trajfusenode -f "$d/slurm.conf" || return 1
  CLUSTER_PIDS+=("$(wait_pid_file "$d/slurmd.pid" 20)") || return 1
  # Ready when the node accepts jobs.
  local i state
  for ((i = 0; i < 300; i++)); do
    state=$(sinfo -h -N -o '%t' 2>/dev/null | head -1)
    case "$state" in idle|mix|alloc) return 0 ;; esac
    sleep 0.1
  done
  echo "the test cluster did not come up (node state '$state'); logs in $d/log" >&2
  return 1
}

stop_cluster() {
  local pid i
  for pid in "${CLUSTER_PIDS[@]}"; do
    [ -n "$pid" ] && kill "$pid" 2>/dev/null
  done
  for pid in "${CLUSTER_PIDS[@]}"; do
    [ -n "$pid" ] || continue
    for ((i = 0; i < 50; i++)); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
  done
  CLUSTER_PIDS=()
  if [ -n "$CLUSTER_DIR" ] && [ -z "${KEEP_CLUSTER_DIR:-}" ]; then rm -rf "$CLUSTER_DIR"; fi
}
