#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# Runs every shipped output with two subsim executables and compares them byte for byte: a
# change that should not change behaviour (a refactoring) must leave every output as it was.
#
#   scripts/compare_outputs.sh BEFORE_EXE AFTER_EXE [WORK_DIR]
#
# The outputs: every shipped vehicle × maneuver × model (revised, augmented) × mode (consistent,
# listing) by simulate; the shipped fits (datasets/fits) and a fit from a shipped trial with a
# predict from it; the shipped sensitivity study and one per method; the thesis report; verify;
# synthesize; estimate of every shipped geometry; describe --json of every vehicle. Both runs
# read the same datasets (SUBSIM_DATASETS) and write under the same relative paths, so that the
# provenance they record is the same. Timing lines (seconds, CPU time) are dropped from the
# comparison of printed text and work_precision.dat; everything else must be identical.
# Prints one line per differing file with its largest relative numeric change, and exits 1 if
# any file differs.
set -euo pipefail
before=$(readlink -f "$1")
after=$(readlink -f "$2")
work=${3:-$(mktemp -d)}
here=$(cd "$(dirname "$0")/.." && pwd)
export SUBSIM_DATASETS=${SUBSIM_DATASETS:-$here/datasets}
mkdir -p "$work/before" "$work/after"

run_all() {  # EXE DIR
  local exe=$1 dir=$2
  cd "$dir"
  {
    for v in "$SUBSIM_DATASETS"/vehicles/*.yaml; do
      vn=$(basename "$v" .yaml)
      "$exe" describe --vehicle "$vn" --json > "describe_$vn.json"
      for m in "$SUBSIM_DATASETS"/maneuvers/*.yaml; do
        mn=$(basename "$m" .yaml)
        for model in revised augmented; do
          for mode in consistent listing; do
            "$exe" simulate --vehicle "$vn" --maneuver "$mn" --model "$model" --mode "$mode" \
              --out "sim_${vn}_${mn}_${model}_${mode}.csv" > /dev/null 2>&1 || echo "simulate $vn $mn $model $mode: exit $?"
          done
        done
      done
    done
    for f in "$SUBSIM_DATASETS"/fits/*.yaml; do
      fn=$(basename "$f" .yaml)
      "$exe" fit --config "$f" --no-plots --out "fit_$fn" || echo "fit $fn: exit $?"
    done
    "$exe" fit --vehicle nps_auv2 --trial zigzag20="$SUBSIM_DATASETS/trials/nps_auv2_zigzag20.csv" \
      --trial turning_circle="$SUBSIM_DATASETS/trials/nps_auv2_turning_circle.csv" --free YVU,YRU,NVU,NRU,YDR,NDR \
      --sensors ins_dvl_depth --no-plots --out fit_zz_tc || echo "fit zz_tc: exit $?"
    "$exe" predict --fit fit_zz_tc --maneuver zigzag10 --samples 50 --no-plots --out predict_zz10 || echo "predict: exit $?"
    for s in "$SUBSIM_DATASETS"/studies/*.yaml; do
      sn=$(basename "$s" .yaml)
      "$exe" sensitivity --config "$s" --samples 64 --no-plots --out "study_$sn" || echo "study $sn: exit $?"
    done
    for method in oat local morris sobol; do
      "$exe" sensitivity --vehicle nps_auv2 --maneuver turning_circle --method "$method" --params YVU,NRU,NDR,YDR \
        --samples 64 --trajectories 4 --no-plots --out "sens_$method" || echo "sensitivity $method: exit $?"
    done
    "$exe" thesis-report --no-plots --out thesis || echo "thesis-report: exit $?"
    "$exe" verify --vehicle nps_auv2 --maneuver turning_circle --duration 60 --no-plots --out verify || echo "verify: exit $?"
    "$exe" synthesize --vehicle nps_auv2 --maneuver zigzag20 --seed 3 --out synth.csv || echo "synthesize: exit $?"
    for g in "$SUBSIM_DATASETS"/geometry/*.yaml; do
      gn=$(basename "$g" .yaml)
      "$exe" estimate --geometry "$g" --out "estimate_$gn.yaml" || echo "estimate $gn: exit $?"
    done
  } > printed.txt 2>&1
}

# Each run in the same folder ($work/run), then moved aside: the absolute paths the provenance
# records are then the same.
for side in before after; do
  rm -rf "$work/run" "$work/$side"
  mkdir -p "$work/run"
  exe=$before
  [ "$side" = after ] && exe=$after
  (run_all "$exe" "$work/run")
  mv "$work/run" "$work/$side"
done

# Timings: the printed "in S s on N threads", verify's CPU seconds per run (report.json
# `seconds`, report.md's seconds column) and work_precision.dat.
for d in before after; do
  sed -E -i 's/ in [0-9.]+ s / in (time) /; s/[0-9.]+ s on [0-9]+ threads/(time) on threads/' "$work/$d/printed.txt"
  find "$work/$d" -name work_precision.dat -delete
  sed -E -i 's/"seconds": [0-9.eE+-]+/"seconds": (time)/' "$work/$d/verify/report.json"
  sed -E -i 's/^(\| (rk4|cvodes[^|]*) \| [^|]+ \| )[0-9.eE+-]+ \|/\1(time) |/' "$work/$d/verify/report.md"
done

python3 - "$work/before" "$work/after" <<'EOF'
import os, re, sys
a_root, b_root = sys.argv[1], sys.argv[2]
num = re.compile(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
differ, files = 0, 0
names = set()
for root in (a_root, b_root):
    for d, _, fs in os.walk(root):
        for f in fs:
            names.add(os.path.relpath(os.path.join(d, f), root))
for rel in sorted(names):
    files += 1
    pa, pb = os.path.join(a_root, rel), os.path.join(b_root, rel)
    if not (os.path.exists(pa) and os.path.exists(pb)):
        print("only in %s: %s" % ("before" if os.path.exists(pa) else "after", rel))
        differ += 1
        continue
    ta, tb = open(pa, "rb").read(), open(pb, "rb").read()
    if ta == tb:
        continue
    differ += 1
    xa, xb = num.findall(ta.decode("utf-8", "replace")), num.findall(tb.decode("utf-8", "replace"))
    worst = 0.0
    if len(xa) == len(xb):
        for u, v in zip(xa, xb):
            fu, fv = float(u), float(v)
            if fu != fv:
                worst = max(worst, abs(fu - fv) / max(abs(fu), abs(fv), 1e-300))
        print("differs: %s (largest relative change %.3g)" % (rel, worst))
    else:
        print("differs: %s (not the same numbers: %d against %d)" % (rel, len(xa), len(xb)))
print("compare_outputs: %d files, %d differ" % (files, differ))
sys.exit(1 if differ else 0)
EOF
