#!/usr/bin/env bash
# The workflow through Slurm (.ci/run): starts a one-node cluster on this machine from
# Debian's slurm-wlm and munge (slurmctld and slurmd on localhost, munged on a private
# socket, everything in a temporary directory and on ports 16817-16818, so that no
# system-wide Slurm or munge is touched), runs three short recordings through the profile
# workflow/profiles/slurm (snakemake --slurm), checks the results and that each recording
# was its own Slurm job with the rule's threads and memory, then stops the daemons.
# Installs the packages when missing (as root). Exit 77 (skipped) without snakemake, or
# without the packages when not root.
# Usage: test_slurm.sh SHANKCAL
set -euo pipefail
shankcal=$(realpath "$1")
here=$(cd "$(dirname "$0")" && pwd)
say() { echo "test_slurm: $*"; }
if ! command -v snakemake >/dev/null; then
  say "snakemake is not installed (scripts/setup.sh installs it); skipped"; exit 77
fi
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  if [ "$(id -u)" -ne 0 ]; then say "slurm-wlm and munge are not installed; skipped"; exit 77; fi
  say "installing slurm-wlm and munge"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends slurm-wlm munge >/dev/null
fi

dir=$(mktemp -d /tmp/shankcal-slurm.XXXXXX)
chmod 755 "$dir"  # munged wants its socket's directory searchable by all
stop() {
  # The daemons this script started, by their pid files (read once: a daemon removes its
  # own as it exits); then their directory.
  local pids=()
  for pid_file in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/sock/munged.pid"; do
    [ -f "$pid_file" ] && pids+=("$(cat "$pid_file")")
  done
  [ ${#pids[@]} -gt 0 ] && kill "${pids[@]}" 2>/dev/null || true
  for _ in $(seq 50); do
    kill -0 "${pids[@]}" 2>/dev/null || break
    sleep 0.1
  done
  rm -rf "$dir"
}
trap stop EXIT

mkdir -m 700 "$dir/munge" && mkdir -m 755 "$dir/sock" && mkdir "$dir/state" "$dir/spool"
head -c 1024 /dev/urandom > "$dir/munge/munge.key" && chmod 400 "$dir/munge/munge.key"
munged --socket="$dir/sock/munge.socket" --key-file="$dir/munge/munge.key" \
  --pid-file="$dir/sock/munged.pid" --log-file="$dir/munge/munged.log" \
  --seed-file="$dir/munge/munged.seed"

host=$(hostname -s)
cpus=$(nproc)
# No accounting (no slurmdbd): snakemake's --slurm asks sacct for a job's state, and on
# "accounting storage is disabled" falls back to scontrol, which knows a finished job
# for MinJobAge seconds.
cat > "$dir/slurm.conf" <<EOF
ClusterName=shankcal-test
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=16817
SlurmdPort=16818
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$dir/sock/munge.socket
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/slurmctld.log
SlurmdLogFile=$dir/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
MpiDefault=none
SwitchType=switch/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core_Memory
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
NodeName=$host NodeAddr=127.0.0.1 CPUs=$cpus RealMemory=2000 State=UNKNOWN
PartitionName=test Nodes=$host Default=YES MaxTime=60 State=UP
EOF
export SLURM_CONF="$dir/slurm.conf"
# snakemake's Slurm executor reads $USER, which a CI shell may not set.
export USER=${USER:-$(id -un)}
slurmctld -f "$SLURM_CONF"
slurmd -f "$SLURM_CONF"
for _ in $(seq 100); do
  sinfo -h -o %T 2>/dev/null | grep -qx idle && break
  sleep 0.2
done
sinfo -h -o %T | grep -qx idle || {
  cat "$dir/slurmctld.log" "$dir/slurmd.log"; say "the node did not come up"; exit 1; }
say "one-node Slurm up ($(sinfo -h -o '%P %N %c CPUs %m MB'))"

cd "$dir"
"$here/make_recordings.sh" "$shankcal" rec
config=(recordings=rec results=out shankcal="$shankcal")
# One status check a second, not the executor's default of one in 30 s, keeps this short.
run() { snakemake --profile "$here/../profiles/slurm" --snakefile "$here/../Snakefile" \
          --max-status-checks-per-second 1 "$@" --config "${config[@]}"; }

run -n > dry.log 2>&1 || { cat dry.log; say "the dry run failed"; exit 1; }
grep -Eq "^calibrate +3 " dry.log || { cat dry.log; say "the dry run does not list 3 jobs"; exit 1; }

start=$SECONDS
run > run.log 2>&1 || { cat run.log; cat .snakemake/slurm_logs/*/*.log; say "the run failed"; exit 1; }
say "3 recordings through Slurm in $((SECONDS - start)) s"
python3 "$here/check_cohort.py" out rec walk_a=ok walk_b=ok walk_c=ok

# Each recording was a Slurm job of its own, with the rule's threads and memory.
jobs=$(scontrol show jobs -o | grep "JobName=snakejob_calibrate_" || true)
completed=$(grep -c "JobState=COMPLETED" <<< "$jobs" || true)
[ "$completed" -eq 3 ] || { echo "$jobs"; say "$completed completed calibrate jobs, want 3"; exit 1; }
bad=$(grep -v "NumCPUs=2 .*MinMemoryNode=200M" <<< "$jobs" || true)
[ -z "$bad" ] || { echo "$bad"; say "a job did not ask for 2 CPUs and 200 MB"; exit 1; }

run -n > again.log 2>&1
grep -q "Nothing to be done" again.log || { cat again.log; say "a second run has something to do"; exit 1; }
say "ok"
