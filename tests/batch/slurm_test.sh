#!/bin/bash
# Runs a 2-shard phrisim sweep as a real Slurm job array on a single-node cluster started here
# (munged, slurmctld, slurmd on 127.0.0.1, private ports, everything in a temp dir), merges the
# shards and compares the result with the unsharded batch, byte for byte except summary.json's
# machine-dependent "resources". Exit 77 (ctest SKIP) when Slurm or munge is not installed.
#   slurm_test.sh PHRISIM SOURCE_DIR
set -euo pipefail
phrisim=${1:?phrisim binary} src=${2:?source dir}

for tool in munged mungekey slurmctld slurmd sbatch sinfo squeue scancel; do
  if ! command -v "$tool" >/dev/null; then
    echo "SKIP: $tool not installed (apt-get install slurm-wlm munge to run this test)"
    exit 77
  fi
done
[[ -x /usr/bin/python3 ]] || { echo "SKIP: /usr/bin/python3 needed to compare the outputs"; exit 77; }

tmp=$(mktemp -d /tmp/phrisim-slurm-XXXXXX)
pids=()
cleanup() {
  set +e
  if [[ -f $tmp/slurm.conf ]]; then
    SLURM_CONF=$tmp/slurm.conf scancel --quiet --user="$(id -un)" 2>/dev/null
  fi
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -9 "$pid" 2>/dev/null
    wait "$pid" 2>/dev/null
  done
  if [[ ${keep:-0} == 1 ]]; then echo "kept $tmp"; else rm -rf "$tmp"; fi
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  for log in "$tmp"/*.log "$tmp"/out.slurm/*.log; do
    [[ -f $log ]] && { echo "--- $log"; tail -20 "$log"; }
  done
  exit 1
}

# munge with its own key, socket and files.
mkdir -p "$tmp/munge" "$tmp/state" "$tmp/spool"
chmod 700 "$tmp/munge"
mungekey -c -k "$tmp/munge/munge.key" >/dev/null 2>&1 || fail "mungekey"
munged -F -f --key-file="$tmp/munge/munge.key" --socket="$tmp/munge/munge.socket" \
  --pid-file="$tmp/munge/munged.pid" --log-file="$tmp/munged.log" \
  --seed-file="$tmp/munge/munged.seed" </dev/null >"$tmp/munged.out" 2>&1 &
pids+=($!)
for _ in $(seq 50); do [[ -S $tmp/munge/munge.socket ]] && break; sleep 0.1; done
[[ -S $tmp/munge/munge.socket ]] || fail "munged did not start"

host=$(hostname -s)
base=$((20000 + ($$ % 2000) * 4))
user=$(id -un)
cat >"$tmp/slurm.conf" <<CONF
ClusterName=phrisimtest
SlurmctldHost=$host(127.0.0.1)
SlurmctldPort=$base
SlurmdPort=$((base + 1))
SlurmUser=$user
SlurmdUser=$user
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
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerParameters=batch_sched_delay=0
MinJobAge=5
ReturnToService=2
MpiDefault=none
NodeName=$host NodeAddr=127.0.0.1 CPUs=$(nproc) State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
export SLURM_CONF=$tmp/slurm.conf
slurmctld -D -i -f "$SLURM_CONF" </dev/null >"$tmp/slurmctld.out" 2>&1 &
pids+=($!)
slurmd -D -f "$SLURM_CONF" </dev/null >"$tmp/slurmd.out" 2>&1 &
pids+=($!)
state=
for _ in $(seq 150); do
  state=$(sinfo -h -o %t 2>/dev/null | head -1 || true)
  [[ $state == idle ]] && break
  sleep 0.2
done
[[ $state == idle ]] || fail "the Slurm node is not idle after 30 s (state '$state')"

cat >"$tmp/sweep.yaml" <<YAML
name: slurm_sweep
plant: {dof: 1, M: 10, D: 25, K: 0}
sim: {engine: linear, duration: 2, dt: 0.001}
metrics: {windows: [1, 2]}
sweep:
  controller.alpha: [0.2, 0.5, 0.8]
  controller.type: [cgt, lqr, ncgt]
YAML

CI=1 "$phrisim" batch --no-plots -o "$tmp/ref" "$tmp/sweep.yaml" >"$tmp/ref.log" 2>&1 ||
  fail "the unsharded batch failed"
timeout 120 "$src/scripts/slurm/phrisim-array.sh" -n 2 -o "$tmp/out" --phrisim "$phrisim" \
  --wait --no-plots "$tmp/sweep.yaml" >"$tmp/array.log" 2>&1 || fail "the Slurm array or its merge failed"
for i in 1 2; do
  [[ -f $tmp/out.slurm/shard-$i/shard-$i-of-2.json ]] || fail "shard $i did not run"
done

/usr/bin/python3 - "$tmp/ref" "$tmp/out" <<'PY' || fail "merged Slurm output differs from the unsharded batch"
import json, os, sys
def tree(root):
    out = {}
    for d, _, files in os.walk(root):
        for f in files:
            if f.startswith(".phrisim"):  # locks and folder claims: bookkeeping, not results
                continue
            p = os.path.join(d, f)
            data = open(p, "rb").read()
            if f == "summary.json":
                j = json.loads(data)
                j.pop("resources", None)
                data = json.dumps(j).encode()
            out[os.path.relpath(p, root)] = data
    return out
a, b = tree(sys.argv[1]), tree(sys.argv[2])
if a != b:
    print("only in ref:", sorted(set(a) - set(b)), "only in merged:", sorted(set(b) - set(a)),
          "different:", sorted(k for k in set(a) & set(b) if a[k] != b[k]))
    sys.exit(1)
print(len(a), "files identical")
PY
echo "PASS: 2-shard Slurm array of 9 points merged equals the unsharded batch"
