#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs over MPI ranks (docs/scaling.md), one check per call:
#   mpi_test.sh SUBSIM DATASETS CHECK     CHECK: sensitivity | multistart | predict | faults
# Each study is run as one process and under `mpirun -np 2` and `-np 3` (2 threads per process
# or rank where the command takes --threads) into the same output path, and every file it writes
# and its standard output must be the same bytes. `faults`:
# a rank that throws is named and ends the job with an error, a rank that crashes ends the job,
# neither hangs (60 s limit) and neither leaves an output folder.
set -euo pipefail
subsim=$1
datasets=$2
check=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mpi=(mpirun --oversubscribe)
[ "$(id -u)" -eq 0 ] && mpi+=(--allow-run-as-root)
export OMPI_MCA_btl=self,vader           # one machine: shared memory only
export OMPI_MCA_btl_vader_single_copy_mechanism=none   # containers without CMA
fail() { echo "FAIL: $*"; exit 1; }

# The same study three ways; every file of the output folder compared byte for byte.
same_three_ways() {
  local out=$work/out
  "$subsim" "$@" --out "$out" >"$work/one.log" 2>"$work/one.err" || fail "one process: $(tail -3 "$work/one.err")"
  mv "$out" "$work/one"
  for np in 2 3; do
    timeout 300 "${mpi[@]}" -np $np "$subsim" "$@" --out "$out" >"$work/np$np.log" 2>"$work/np$np.err" ||
      fail "mpirun -np $np: $(tail -5 "$work/np$np.err")"
    # the runs were dealt out: rank 0 reports every rank's share, and the shares differ by one
    # at most and add up to the study's runs
    local share
    share=$(grep -E "^[a-z]+: [0-9]+ runs over $np MPI ranks:" "$work/np$np.err") || fail "-np $np: no share line on stderr"
    python3 - "$share" "$np" <<'PY' || fail "-np $np: the runs were not dealt out evenly: $share"
import sys
head, counts = sys.argv[1].split(" MPI ranks:")
total, np_ = int(head.split(": ")[1].split(" ")[0]), int(sys.argv[2])
c = [int(x) for x in counts.split(",")]
assert len(c) == np_ and sum(c) == total and max(c) - min(c) <= 1 and min(c) > 0, c
PY
    local n=0
    for f in "$work/one"/*; do
      cmp -s "$f" "$out/$(basename "$f")" || fail "-np $np: $(basename "$f") differs from the one-process run"
      n=$((n + 1))
    done
    [ "$(ls "$out" | wc -l)" -eq "$n" ] || fail "-np $np wrote other files than the one-process run"
    # rank 0 alone prints: the summary once, as the one process does (but for its timing)
    cmp -s <(sed -E 's/in [0-9.]+ s/in T s/' "$work/one.log") <(sed -E 's/in [0-9.]+ s/in T s/' "$work/np$np.log") ||
      fail "-np $np: standard output differs from the one-process run"
    rm -rf "$out"
    echo "$check: -np $np: $n files, byte-identical to the one-process run; $share"
  done
}

trial=$datasets/trials/nps_auv2_zigzag20.csv
case $check in
  sensitivity)
    same_three_ways sensitivity --vehicle nps_auv2 --maneuver zigzag20 --method sobol --samples 64 \
      --params YVU,NRU,NDR --no-plots --threads 2 ;;
  multistart)
    same_three_ways fit --vehicle nps_auv2 --trial "zigzag20=$trial" --free YVU,NRU,NDR --sensors ins_dvl_depth \
      --duration 40 --multistart 5 --no-plots ;;
  predict)
    "$subsim" fit --vehicle nps_auv2 --trial "zigzag20=$trial" --free YVU,NRU,NDR --sensors ins_dvl_depth \
      --duration 40 --no-plots --out "$work/fit" >/dev/null
    same_three_ways predict --fit "$work/fit" --maneuver turning_circle --samples 40 --no-plots --threads 2 ;;
  faults)
    study=(sensitivity --vehicle nps_auv2 --maneuver zigzag20 --method sobol --samples 64 --params YVU,NRU,NDR
           --no-plots --threads 1 --out "$work/s")
    set +e
    SUBSIM_FAULT_RANK=1 timeout 60 "${mpi[@]}" -np 2 -x SUBSIM_FAULT_RANK "$subsim" "${study[@]}" >"$work/f.log" 2>&1
    code=$?
    set -e
    [ $code -ne 0 ] && [ $code -ne 124 ] || fail "a throwing rank: exit code $code (124: it hung)"
    grep -q "rank 1: injected fault" "$work/f.log" || fail "the failed rank is not named: $(head -5 "$work/f.log")"
    [ ! -e "$work/s" ] || fail "a failed job left its output folder"
    echo "faults: a throwing rank is named and ends the job (exit $code)"
    set +e
    SUBSIM_FAULT_RANK=1:crash timeout 60 "${mpi[@]}" -np 2 -x SUBSIM_FAULT_RANK "$subsim" "${study[@]}" >"$work/c.log" 2>&1
    code=$?
    set -e
    [ $code -ne 0 ] && [ $code -ne 124 ] || fail "a crashing rank: exit code $code (124: it hung)"
    [ ! -e "$work/s" ] || fail "a crashed job left its output folder"
    echo "faults: a crashing rank ends the job (exit $code)" ;;
  *) fail "unknown check $check" ;;
esac
