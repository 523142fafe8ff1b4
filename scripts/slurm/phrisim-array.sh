#!/bin/bash
# Runs a phrisim sweep on a Slurm cluster as a job array, one shard per array task, then merges
# the shards into one batch output (the same files as `phrisim batch` on one machine).
#
#   scripts/slurm/phrisim-array.sh [-n SHARDS] [-o DIR] [-j JOBS] [--phrisim PATH] [--wait]
#                                  [--no-plots] [--print] [--sbatch ARG]... SCENARIO.yaml...
#
#   -n SHARDS      array tasks (default 2); task I runs `phrisim batch --shard I/SHARDS`
#   -o DIR         merged output (default results); shards go to DIR.slurm/shard-I/, the
#                  sbatch scripts and logs to DIR.slurm/
#   -j JOBS        worker threads per task (default: SLURM_CPUS_PER_TASK, else 1); the array
#                  tasks ask for that many CPUs
#   --phrisim P    the phrisim binary (default: build/phrisim of this checkout, else on PATH)
#   --wait         wait for the merge and exit with its code (0 ok, 1 some point failed or
#                  the merge could not complete)
#   --no-plots     passed to the merge
#   --print        write the sbatch scripts and print the commands, submit nothing
#   --sbatch ARG   an extra sbatch argument for both jobs (e.g. --sbatch --partition=long)
#
# The tasks run with --resume, so resubmitting the same command after a failure only redoes
# what is missing. The merge job runs after all tasks (afterany) and refuses, naming them,
# points that are missing. DIR must be on a file system every node sees.
set -euo pipefail

shards=2 out=results jobs= phrisim= wait=0 plots=1 print=0
sbatch_args=() scenarios=()
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
usage() { sed -n '2,24p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//' >&2; exit 2; }
while (($#)); do
  case $1 in
    -n|--shards) shards=${2:?}; shift 2 ;;
    -o|--output) out=${2:?}; shift 2 ;;
    -j|--jobs) jobs=${2:?}; shift 2 ;;
    --phrisim) phrisim=${2:?}; shift 2 ;;
    --wait) wait=1; shift ;;
    --no-plots) plots=0; shift ;;
    --print) print=1; shift ;;
    --sbatch) sbatch_args+=("${2:?}"); shift 2 ;;
    -h|--help) usage ;;
    --) shift; scenarios+=("$@"); break ;;
    -*) echo "phrisim-array.sh: error: unknown option $1" >&2; usage ;;
    *) scenarios+=("$1"); shift ;;
  esac
done
((${#scenarios[@]})) || { echo "phrisim-array.sh: error: no scenario files" >&2; usage; }
[[ $shards =~ ^[1-9][0-9]*$ ]] || { echo "phrisim-array.sh: error: -n must be >= 1" >&2; exit 2; }
jobs=${jobs:-${SLURM_CPUS_PER_TASK:-1}}
[[ $jobs =~ ^[1-9][0-9]*$ ]] || { echo "phrisim-array.sh: error: -j must be >= 1" >&2; exit 2; }
if [[ -z $phrisim ]]; then
  if [[ -x $here/../../build/phrisim ]]; then phrisim=$here/../../build/phrisim
  else phrisim=$(command -v phrisim || true); fi
fi
[[ -n $phrisim && -x $phrisim ]] || { echo "phrisim-array.sh: error: phrisim binary not found (use --phrisim)" >&2; exit 2; }
phrisim=$(realpath "$phrisim")

# Everything absolute: the jobs may start in another directory on another node.
abs_scenarios=()
for s in "${scenarios[@]}"; do
  [[ -f $s ]] || { echo "phrisim-array.sh: error: $s: no such scenario file" >&2; exit 2; }
  abs_scenarios+=("$(realpath "$s")")
done
"$phrisim" validate "${abs_scenarios[@]}" >/dev/null
mkdir -p "$out"
out=$(realpath "$out")
work=${out%/}.slurm
mkdir -p "$work"

q() { printf '%q ' "$@"; }
cat >"$work/array.sbatch" <<SB
#!/bin/bash
#SBATCH --job-name=phrisim-shard
#SBATCH --cpus-per-task=$jobs
#SBATCH --output=$work/shard-%a.log
# Shard \$SLURM_ARRAY_TASK_ID of $shards; exit 1 only means that some point failed (see the log).
exec $(q "$phrisim") batch --resume --shard "\$SLURM_ARRAY_TASK_ID/$shards" -j $jobs \\
  -o "$work/shard-\$SLURM_ARRAY_TASK_ID" $(q "${abs_scenarios[@]}")
SB
merge_dirs=()
for ((i = 1; i <= shards; i++)); do merge_dirs+=("$work/shard-$i"); done
merge_flags=()
((plots)) || merge_flags+=(--no-plots)
cat >"$work/merge.sbatch" <<SB
#!/bin/bash
#SBATCH --job-name=phrisim-merge
#SBATCH --output=$work/merge.log
exec $(q "$phrisim") merge $(q "${merge_dirs[@]}") -o $(q "$out") ${merge_flags[*]:-}
SB

array_cmd=(sbatch --parsable --array="1-$shards" "${sbatch_args[@]}" "$work/array.sbatch")
if ((print)); then
  echo "${array_cmd[*]}"
  echo "sbatch --parsable --dependency=afterany:<array job> ${sbatch_args[*]} ${wait:+--wait} $work/merge.sbatch"
  exit 0
fi
array_id=$("${array_cmd[@]}")
array_id=${array_id%%;*}
echo "phrisim-array.sh: array job $array_id ($shards shards) -> $work/shard-*" >&2
merge_cmd=(sbatch --parsable --dependency="afterany:$array_id" "${sbatch_args[@]}")
((wait)) && merge_cmd+=(--wait)
merge_cmd+=("$work/merge.sbatch")
if ((wait)); then
  set +e
  merge_id=$("${merge_cmd[@]}")
  rc=$?
  set -e
  echo "phrisim-array.sh: merge job ${merge_id%%;*} ended with exit $rc; merged output in $out (log $work/merge.log)" >&2
  exit $rc
fi
merge_id=$("${merge_cmd[@]}")
echo "phrisim-array.sh: merge job ${merge_id%%;*} runs after it -> $out (log $work/merge.log)" >&2
