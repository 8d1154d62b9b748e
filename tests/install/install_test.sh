#!/usr/bin/env bash
# SPDX-License-Identifier: BSD-3-Clause
# The installed package, as a consumer sees it: `cmake --install` into a fresh prefix puts the
# executable, libraries, headers under include/subsim/, datasets and the CMake package there; the
# installed subsim finds its datasets beside itself; an outside project builds against
# find_package(subsim CONFIG REQUIRED) and gets the CLI's numbers for the NPS turning circle.
# With PYTHON, the installed Python module too: it imports from the prefix, finds the installed
# datasets and gives the CLI's numbers.
# Usage: install_test.sh BUILD_DIR CONSUMER_SOURCE_DIR [PYTHON]
set -euo pipefail
build=$1
consumer=$2
python=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
libdir=$(sed -n 's/^CMAKE_INSTALL_LIBDIR:PATH=//p' "$build/CMakeCache.txt")
for f in bin/subsim include/subsim/model/simulator.h include/subsim/fitting/fit.h \
         share/subsim/datasets/vehicles/nps_auv2.yaml share/subsim/datasets/maneuvers/turning_circle.yaml \
         "$libdir/libsubsim_model.a" "$libdir/cmake/subsim/subsimConfig.cmake" "$libdir/cmake/subsim/subsimConfigVersion.cmake"; do
  [[ -e $prefix/$f ]] || { echo "not installed: $f"; exit 1; }
done
if compgen -G "$prefix/include/subsim/*/*_internal.h" > /dev/null; then echo "internal headers installed"; exit 1; fi
# The installed executable, away from the source tree's environment, finds its own datasets.
(unset SUBSIM_DATASETS; "$prefix/bin/subsim" vehicles) | grep '^nps_auv2 ' > /dev/null || { echo "installed subsim lists no vehicles"; exit 1; }
# A missing datasets folder is an error that says how to point at one.
if SUBSIM_DATASETS=$work/nowhere "$prefix/bin/subsim" describe --vehicle nps_auv2 2> "$work/err.txt"; then
  echo "a missing datasets folder was not an error"; exit 1
fi
grep -q SUBSIM_DATASETS "$work/err.txt" || { echo "no hint about SUBSIM_DATASETS:"; cat "$work/err.txt"; exit 1; }
# The consumer project.
cmake -S "$consumer" -B "$work/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release > "$work/configure.log" ||
  { cat "$work/configure.log"; exit 1; }
cmake --build "$work/consumer" -j2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }
# A consumer built with packages made unfindable: it configures, builds, and its link line names
# none of the libraries in FORBIDDEN (a regular expression).
#   limited_consumer NAME FORBIDDEN PACKAGE...
limited_consumer() {
  local name=$1 forbidden=$2
  shift 2
  local off=()
  for p in "$@"; do off+=("-DCMAKE_DISABLE_FIND_PACKAGE_$p=ON"); done
  cmake -S "$(dirname "$consumer")/$name" -B "$work/$name" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
        "${off[@]}" > "$work/${name}_configure.log" 2>&1 ||
    { echo "$name does not configure without $*:"; cat "$work/${name}_configure.log"; exit 1; }
  cmake --build "$work/$name" -j2 > "$work/${name}_build.log" 2>&1 || { cat "$work/${name}_build.log"; exit 1; }
  if grep -riE "$forbidden" "$work/$name/CMakeFiles/consumer.dir/link.txt"; then
    echo "$name links a dependency it should not need"; exit 1
  fi
}
# Files without the fitting stack (subsim::io), with Ceres, SUNDIALS, Boost and Threads out of
# reach; it gets the same numbers (below).
limited_consumer io_only "ceres|sundials|boost|glog" Ceres SUNDIALS Boost Threads
# The physics alone (subsim::model) with yaml-cpp and nlohmann-json out of reach as well: it
# links with Eigen only, and its coast-down meets the closed form.
limited_consumer physics_only "yaml|json|ceres|sundials|boost|glog" yaml-cpp nlohmann_json Ceres SUNDIALS Boost Threads
ph=$("$work/physics_only/consumer") || { echo "the physics-only consumer's coast-down is off its closed form: $ph"; exit 1; }
echo "physics-only consumer (Eigen alone): $ph"
data=$prefix/share/subsim/datasets
# The installed library finds the installed datasets, not the build tree's (which may be gone).
found=$(unset SUBSIM_DATASETS; "$work/consumer/consumer_datasets")
[[ $(realpath "$(head -1 <<<"$found")") == $(realpath "$data") ]] ||
  { echo "the installed library's datasets_dir() is not the installed datasets: $found"; exit 1; }
[[ $(realpath "$(tail -1 <<<"$found")") == $(realpath "$data/vehicles/nps_auv2.yaml") ]] ||
  { echo "the installed library resolves nps_auv2 elsewhere: $found"; exit 1; }
echo "installed library's datasets: $(head -1 <<<"$found")"
mine=$("$work/consumer/consumer" "$data/vehicles/nps_auv2.yaml" "$data/maneuvers/turning_circle.yaml")
(unset SUBSIM_DATASETS; "$prefix/bin/subsim" simulate --vehicle nps_auv2 --maneuver turning_circle --out "$work/tc.csv" > /dev/null)
cli=$(tail -1 "$work/tc.csv" | cut -d, -f1-4,7)
only=$("$work/io_only/consumer" "$data/vehicles/nps_auv2.yaml" "$data/maneuvers/turning_circle.yaml")
[[ $only == "$mine" ]] || { echo "io consumer: $only, full consumer: $mine"; exit 1; }
echo "io consumer (no Ceres, SUNDIALS, Boost): $only"
echo "consumer: $mine"
echo "CLI:      $cli"
python3 - "$mine" "$cli" <<'PY'
import sys
a = [float(x) for x in sys.argv[1].split(",")]
b = [float(x) for x in sys.argv[2].split(",")]
worst = max(abs(x - y) / max(1.0, abs(y)) for x, y in zip(a, b))
print(f"largest relative difference {worst:.2e}")
sys.exit(0 if worst < 1e-8 else 1)
PY
if [[ -n $python ]]; then
  site=$prefix/lib/python3/dist-packages
  for f in __init__.py __init__.pyi py.typed; do
    [[ -e $site/subsim/$f ]] || { echo "Python module not installed in $site: no subsim/$f"; exit 1; }
  done
  (unset SUBSIM_DATASETS; cd "$work" && PYTHONPATH=$site PYTHONDONTWRITEBYTECODE=1 "$python" - "$prefix" "$cli" <<'PY'
import os, sys
import subsim
prefix, cli = sys.argv[1], [float(x) for x in sys.argv[2].split(",")]
assert os.path.dirname(os.path.dirname(subsim.__file__)).startswith(prefix), subsim.__file__
assert os.path.realpath(subsim.datasets_dir()) == os.path.realpath(os.path.join(prefix, "share/subsim/datasets")), \
    subsim.datasets_dir()
t = subsim.simulate(subsim.load_vehicle("nps_auv2"), "turning_circle")
mine = [t[c][-1] for c in ("t", "x", "y", "z", "psi")]
worst = max(abs(x - y) / max(1.0, abs(y)) for x, y in zip(mine, cli))
print("installed Python module: datasets %s, largest relative difference %.2e" % (subsim.datasets_dir(), worst))
sys.exit(0 if worst < 1e-8 else 1)
PY
  ) || { echo "the installed Python module failed"; exit 1; }
fi
