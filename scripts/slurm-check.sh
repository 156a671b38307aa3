#!/usr/bin/env bash
# Runs docs/sharding.md's Slurm job array on this machine, by hand (not part of
# npm test: the 4096-cell sweep takes minutes). It starts a single-node Slurm
# cluster of its own (munged, slurmctld and slurmd with a slurm.conf, key, state
# and logs in a temporary folder; no systemd needed), submits the doc's
# sweep.sbatch with the doc's two submission lines, waits for the array and the
# dependent merge job, and compares the merged grid.csv and heatmap.svg with the
# same sweep run without --shard, byte for byte. Prints PASS or FAIL with the
# figures; the daemons are stopped and the folder removed on exit, whatever happens.
#
# Usage: bash scripts/slurm-check.sh   (tried as root only; installs Debian's
# slurm-wlm and munge through setup.sh --slurm when missing). The daemons listen on ports 6817 and 6818, Slurm's own; set
# SLURM_CHECK_CTLD_PORT and SLURM_CHECK_SLURMD_PORT when these are taken.
set -euo pipefail
cd "$(dirname "$0")/.."
repo=$PWD
doc=docs/sharding.md
script=docs/examples/sweep.sbatch

say() { printf '[slurm-check] %s\n' "$*"; }
fail() { printf '[slurm-check] FAIL: %s\n' "$*" >&2; exit 1; }

# --- what is run: the doc's own text ----------------------------------------

# The doc quotes docs/examples/sweep.sbatch in the ```sh block after the line
# naming `sweep.sbatch`; the two must be the same text, so what runs here is
# what the doc shows.
check_doc_quotes_the_script() {
  local quoted
  quoted=$(awk '/^`sweep\.sbatch`/ { found = 1; next }
                found && /^```sh$/ { inside = 1; next }
                inside && /^```$/ { exit }
                inside { print }' "$doc")
  [ -n "$quoted" ] || fail "$doc has no \`\`\`sh block after the line naming \`sweep.sbatch\`"
  diff <(printf '%s\n' "$quoted") "$script" >&2 \
    || fail "$doc's sweep.sbatch block differs from $script (above: < the doc, > the file)"
}

# The doc's submission lines and its merge: the array, then the merge job that
# waits for it (afterok).
read_doc_lines() {
  submit_array=$(grep -m1 '^job=\$(sbatch ' "$doc") || fail "$doc has no line starting 'job=\$(sbatch '"
  submit_merge=$(grep -m1 '^sbatch --dependency=' "$doc") || fail "$doc has no line starting 'sbatch --dependency='"
  # The unsharded sweep: the script's els command (its continuation lines joined)
  # up to --shard.
  unsharded=$(sed -n '/^els sweep /,$p' "$script" | sed -e ':a' -e '/\\$/{N;s/\\\n//;ba}' | tr -s ' ' \
    | sed 's/ --shard auto.*$//')
  [[ "$unsharded" == "els sweep "* && "$unsharded" != *--shard* ]] \
    || fail "$script's command is not 'els sweep … --shard auto …': $unsharded"
}

# --- Slurm and munge on this machine ------------------------------------------

install_slurm_when_missing() {
  local cmd missing=false
  for cmd in munged slurmctld slurmd sbatch sinfo squeue scontrol scancel; do
    command -v "$cmd" >/dev/null || missing=true
  done
  if $missing; then
    say "Slurm or munge is missing: installing them (bash scripts/setup.sh --slurm)"
    bash scripts/setup.sh --slurm
  fi
}

# The els binary the jobs run, as scripts/sharding-check.sh finds it.
find_els() {
  [ -x target/release/els ] || { say "building els (cargo build --release --bin els)"; cargo build --release --bin els; }
  export PATH="$repo/target/release:$PATH"
}

# A minimal single-node slurm.conf: this machine's CPUs and memory (slurmd -C),
# no plugin that puts jobs in cgroups (proctrack/linuxproc, task/none, no
# cgroup.conf) so that it runs in a container without systemd, everything under
# $tmp, the daemons run as the user running this script.
write_slurm_conf() {
  local node hardware
  node=$(hostname -s)
  hardware=$(slurmd -C | head -1 | sed 's/^NodeName=[^ ]* //')
  [[ "$hardware" == CPUs=* ]] || fail "slurmd -C did not describe this machine: $hardware"
  cpus=$(sed 's/^CPUs=\([0-9]*\).*/\1/' <<<"$hardware")
  mkdir -p "$tmp/state" "$tmp/spool"
  cat >"$tmp/slurm.conf" <<EOF
ClusterName=elscheck
SlurmctldHost=$node
SlurmUser=$(id -un)
SlurmdUser=$(id -un)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$tmp/munge/munge.socket
StateSaveLocation=$tmp/state
SlurmdSpoolDir=$tmp/spool
SlurmctldPidFile=$tmp/slurmctld.pid
SlurmdPidFile=$tmp/slurmd.pid
SlurmctldLogFile=$tmp/slurmctld.log
SlurmdLogFile=$tmp/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
MpiDefault=none
ReturnToService=2
MinJobAge=600
NodeName=$node $hardware State=UNKNOWN
PartitionName=check Nodes=$node Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$tmp/slurm.conf
}

# A munge key and socket of this check's own, so no system munged is needed or touched.
start_munged() {
  mkdir -m 700 "$tmp/munge"
  dd if=/dev/urandom of="$tmp/munge/munge.key" bs=1024 count=1 status=none
  chmod 400 "$tmp/munge/munge.key"
  munged --foreground --force --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
    --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munge/munged.log" \
    --seed-file="$tmp/munge/munged.seed" >"$tmp/munge/stdout" 2>&1 &
  munged_pid=$!
  wait_for "munged's socket" 20 test -S "$tmp/munge/munge.socket"
}

start_slurm_daemons() {
  slurmctld -D -f "$SLURM_CONF" >"$tmp/slurmctld.stdout" 2>&1 &
  slurmctld_pid=$!
  wait_for "slurmctld to answer" 30 scontrol ping
  slurmd -D -f "$SLURM_CONF" >"$tmp/slurmd.stdout" 2>&1 &
  slurmd_pid=$!
  wait_for "sinfo to show the node idle" 60 node_is_idle
}

node_is_idle() { [ "$(sinfo -h -N -o '%T' 2>/dev/null)" = idle ]; }

# wait_for WHAT SECONDS COMMAND…: runs COMMAND each half second until it succeeds;
# fails at once when a daemon started here has died.
wait_for() {
  local what=$1 limit=$2 tries name pid
  shift 2
  for ((tries = 0; tries < limit * 2; tries++)); do
    "$@" >/dev/null 2>&1 && return 0
    for name in munged slurmctld slurmd; do
      pid=${name}_pid
      pid=${!pid:-}
      [ -z "$pid" ] || kill -0 "$pid" 2>/dev/null || fail "$name stopped while waiting for $what"
    done
    sleep 0.5
  done
  fail "waited ${limit} s for $what"
}

# On exit, whatever happened: the logs when it failed, the jobs cancelled, the
# daemons stopped (by their process ids), the folder removed.
clean_up() {
  local rc=$? pid
  if [ "$rc" != 0 ] && [ -d "$tmp" ]; then
    for log in "$tmp"/slurmctld.log "$tmp"/slurmd.log "$tmp"/munge/munged.log "$tmp"/*.stdout "$tmp"/work/*.out; do
      [ -s "$log" ] && { printf '\n--- %s (last lines)\n' "${log#"$tmp"/}" >&2; tail -n 15 "$log" >&2; }
    done
  fi
  if [ -n "${slurmctld_pid:-}" ] && kill -0 "$slurmctld_pid" 2>/dev/null; then
    scancel --quiet --user "$(id -un)" 2>/dev/null || true
    for _ in 1 2 3 4 5 6 7 8 9 10; do
      [ -z "$(squeue -h -o %i 2>/dev/null)" ] && break
      sleep 1
    done
  fi
  for pid in ${slurmd_pid:-} ${slurmctld_pid:-} ${munged_pid:-}; do
    kill "$pid" 2>/dev/null || true
    wait "$pid" 2>/dev/null || true
  done
  rm -rf "$tmp"
  [ "$rc" = 0 ] || printf '[slurm-check] FAIL (exit %s)\n' "$rc" >&2
}

# --- the run --------------------------------------------------------------------

# Waits for the array tasks and the merge job to leave the queue; fails at once if
# the merge can never start (a task failed, so afterok is never met).
wait_for_jobs() {
  local limit=$1 started reason
  started=$SECONDS
  while [ -n "$(squeue -h -o %i)" ]; do
    reason=$(squeue -h -j "$merge_job" -o %r 2>/dev/null || true)
    [ "$reason" = DependencyNeverSatisfied ] && fail "a task of array job $job failed: the merge job never starts"
    ((SECONDS - started < limit)) || fail "the jobs were still in the queue after $limit s"
    sleep 1
  done
}

# Every task and the merge job ended COMPLETED with exit code 0:0.
check_job_states() {
  local id states
  for id in "$job" "$merge_job"; do
    states=$(scontrol -o show job "$id" | grep -o 'JobState=[A-Z_]* .* ExitCode=[0-9:]*' \
      | sed 's/JobState=\([A-Z_]*\) .* ExitCode=\([0-9:]*\)/\1 \2/' | sort | uniq -c)
    say "job $id: $(awk '{ printf "%s%s task%s %s, exit code %s", sep, $1, ($1 == 1 ? "" : "s"), $2, $3; sep = "; " }' <<<"$states")"
    [ -n "$states" ] && ! grep -qv ' COMPLETED 0:0$' <<<"$states" || fail "job $id did not complete with exit code 0"
  done
}

tmp=$(mktemp -d)
trap clean_up EXIT
trap 'exit 130' INT
trap 'exit 143' TERM
ctld_port=${SLURM_CHECK_CTLD_PORT:-6817}
slurmd_port=${SLURM_CHECK_SLURMD_PORT:-6818}

check_doc_quotes_the_script
read_doc_lines
install_slurm_when_missing
find_els
write_slurm_conf
start_munged
start_slurm_daemons
version=$(sinfo --version)
say "$version: node $(hostname -s) idle with $cpus CPUs (slurm.conf, state and logs in $tmp, removed on exit)"

# The jobs run in a folder of their own, as on a cluster: the script, scenarios/.
mkdir "$tmp/work"
cd "$tmp/work"
cp "$repo/$script" sweep.sbatch
ln -s "$repo/scenarios" scenarios

t0=$SECONDS
say "submitting, as docs/sharding.md writes it: $submit_array; $submit_merge"
eval "$submit_array"
[[ "$job" =~ ^[0-9]+$ ]] || fail "sbatch --parsable printed '$job', not a job id"
merge_out=$(eval "$submit_merge")
merge_job=${merge_out##* }
[[ "$merge_job" =~ ^[0-9]+$ ]] || fail "the merge's sbatch printed '$merge_out'"
wait_for_jobs 3600
slurm_seconds=$((SECONDS - t0))
check_job_states
shards=$(find shards -mindepth 1 -maxdepth 1 -type d | wc -l)
recorded=$(grep -l '"system": "Slurm job array"' shards/*/shard.json | wc -l)
[ "$recorded" = "$shards" ] || fail "$recorded of $shards shards' shard.json record a Slurm job array"
say "array job $job: $shards shards, each shard.json naming the Slurm job array; the tasks printed:"
cat els-sweep-"$job"_*.out
say "merge job $merge_job printed: $(tr -d '\n' <slurm-"$merge_job".out)"

say "the same sweep without --shard: $unsharded --out whole"
t0=$SECONDS
bash -c "$unsharded --out whole" >/dev/null
whole_seconds=$((SECONDS - t0))

for f in grid.csv heatmap.svg; do
  [ -s "sweep/$f" ] || fail "the merge wrote no sweep/$f"
  cmp "whole/$f" "sweep/$f" || fail "the merged $f differs from the unsharded run's"
done
say "PASS: $version, $shards array tasks and the merge in $slurm_seconds s; the unsharded sweep in $whole_seconds s; merged grid.csv ($(wc -l <sweep/grid.csv) lines) and heatmap.svg = the unsharded run's, byte for byte (cmp)"
