#!/usr/bin/env bash
# A single-node Slurm (slurm-wlm) on this machine, and one sweep through `ffdtb sweep --emit-slurm`
# on it: installs slurm-wlm and munge (Debian packages; needs root), writes a one-node slurm.conf
# for localhost, starts munged, slurmctld and slurmd, submits the emitted job array and its merge
# job, waits for them and checks that every array task ran and the merge wrote sweep.csv.
# Not run in CI (it starts system daemons). docs/slurm.md explains each step.
#
# Usage: bash scripts/slurm_localhost.sh [FFDTB_BINARY] [SWEEP_YAML] [OUT_DIR]
#   defaults: build/bin/ffdtb, assets/scenarios/sweeps/detector_noise_ci.yaml, /tmp/ffdtb-slurm
# Environment: SHARDS (array tasks, default 2), KEEP=1 leaves the daemons running afterwards.
set -euo pipefail
cd "$(dirname "$0")/.."
ffdtb="$(realpath "${1:-build/bin/ffdtb}")"
sweep="$(realpath "${2:-assets/scenarios/sweeps/detector_noise_ci.yaml}")"
out="${3:-/tmp/ffdtb-slurm}"
shards="${SHARDS:-2}"
[[ -x "$ffdtb" ]] || { echo "slurm_localhost: $ffdtb is not an executable (build first)" >&2; exit 2; }
[[ "$(id -u)" == 0 ]] || { echo "slurm_localhost: needs root (apt-get, system daemons)" >&2; exit 2; }

# 1. Packages.
if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends slurm-wlm munge
fi

# 2. munge: a key (the package makes one; make it if absent) and the daemon.
if [[ ! -s /etc/munge/munge.key ]]; then
  dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key 2>/dev/null
fi
chown munge:munge /etc/munge/munge.key && chmod 400 /etc/munge/munge.key
mkdir -p /run/munge && chown munge:munge /run/munge
started_munge=0
if ! pgrep -x munged >/dev/null; then
  su -s /bin/sh munge -c /usr/sbin/munged
  started_munge=1
fi
munge -n | unmunge >/dev/null  # the round trip slurm needs

# 3. slurm.conf: this host as controller and the one compute node, its CPUs and memory as slurmd
#    sees them; no cgroups (containers often lack them): processes tracked by /proc, no task
#    affinity, no accounting database.
host="$(hostname -s)"
node_line="$(slurmd -C | head -1)"  # NodeName=<host> CPUs=... RealMemory=...
mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat >/etc/slurm/slurm.conf <<EOF
# Written by scripts/slurm_localhost.sh: a single-node cluster on localhost.
ClusterName=ffdtb-local
SlurmctldHost=${host}(127.0.0.1)
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
${node_line% UpTime=*} NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=local Nodes=${host} Default=YES MaxTime=INFINITE State=UP
EOF

# 4. The daemons (no systemd in a container: started directly, detached).
pgrep -x slurmctld >/dev/null || slurmctld
pgrep -x slurmd >/dev/null || slurmd
for _ in $(seq 60); do
  state="$(sinfo -h -n "$host" -o %t 2>/dev/null || true)"
  [[ "$state" == idle* || "$state" == mix* ]] && break
  sleep 1
done
sinfo
[[ "$state" == idle* || "$state" == mix* ]] || { echo "slurm_localhost: node not idle ($state)" >&2; exit 1; }

# 5. The sweep: emit, submit, wait.
rm -rf "$out"
"$ffdtb" sweep "$sweep" --emit-slurm --slurm-shards "$shards" -j 1 --slurm-time 00:20:00 --out "$out"
bash "$out/submit.sh" | tee "$out/submitted.txt"
array_id="$(sed -n 's/^queued array \([0-9]*\).*/\1/p' "$out/submitted.txt")"
merge_id="$(sed -n 's/^Submitted batch job \([0-9]*\)$/\1/p' "$out/submitted.txt")"
[[ -n "$array_id" && -n "$merge_id" ]] || { echo "slurm_localhost: submit.sh printed no job ids" >&2; exit 1; }
for _ in $(seq 1200); do
  [[ -z "$(squeue -h 2>/dev/null)" ]] && break
  sleep 1
done
[[ -z "$(squeue -h)" ]] || { echo "slurm_localhost: jobs still queued after 20 min" >&2; squeue; exit 1; }

# 6. Checks: the controller saw every array task and then the merge exit 0 (no accounting
#    database here, so its log is the record), each shard wrote its results and the merge the CSV.
log=/var/log/slurm/slurmctld.log
for ((i = 0; i < shards; i++)); do
  grep -q "_job_complete: JobId=${array_id}_${i}(.*WEXITSTATUS 0" "$log" ||
    { echo "slurm_localhost: array task $i did not exit 0" >&2; cat "$out/slurm/shard-$i.log" >&2; exit 1; }
  [[ -s "$out/results-$i-of-$shards.jsonl" ]] ||
    { echo "slurm_localhost: shard $i wrote no results" >&2; exit 1; }
  grep -q "runs: 0 resumed" "$out/slurm/shard-$i.log" ||
    { echo "slurm_localhost: shard $i log lacks its summary line" >&2; exit 1; }
done
grep -q "_job_complete: JobId=${merge_id} WEXITSTATUS 0" "$log" ||
  { echo "slurm_localhost: merge job did not exit 0" >&2; cat "$out/slurm/merge.log" >&2; exit 1; }
[[ -s "$out/sweep.csv" ]] || { echo "slurm_localhost: no sweep.csv" >&2; exit 1; }
echo "--- slurmctld.log"
grep -E "JobId=(${array_id}|${merge_id})[_( ]" "$log" | grep -E "Allocate|_job_complete"
for ((i = 0; i < shards; i++)); do
  echo "--- shard-$i.log"
  tr '\r' '\n' <"$out/slurm/shard-$i.log" | grep -v '\[[#.]*\]'
done
echo "--- merge.log"; cat "$out/slurm/merge.log"
echo "--- sweep.csv"; cat "$out/sweep.csv"
echo "slurm_localhost: ok: array job $array_id ($shards tasks) and merge job $merge_id ran on $host"

# 7. Stop the daemons this script runs, by their pid files, unless asked to keep them.
if [[ "${KEEP:-0}" != 1 ]]; then
  kill "$(cat /run/slurmd.pid)" "$(cat /run/slurmctld.pid)" 2>/dev/null || true
  if [[ "$started_munge" == 1 ]]; then kill "$(cat /run/munge/munged.pid)" 2>/dev/null || true; fi
fi
