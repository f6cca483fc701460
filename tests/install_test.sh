#!/usr/bin/env bash
# The ways rths is installed, each as its users install it:
#  1. cmake --install BUILD --prefix P, then P moved elsewhere: P/bin/rths finds its libraries,
#     data and scripts inside P (rths --version says where), runs the shipped quickstart study to
#     the build tree's bits, the Python package imports from P and simulates, the example plug-in
#     builds against P (find_package(rths)) and runs, and octave-cli runs rths.simulate with
#     addpath(P/share/rths/matlab) only.
#  2. pip: a fresh venv (--system-site-packages: Debian's numpy), pip install --no-build-isolation
#     of the source tree (reusing BUILD, so as not to build twice), then from another folder
#     `import rths` and rths.simulate(), the venv's `rths run` of the quickstart (same bits), and
#     pip uninstall removes the package and the command.
#   install_test.sh SOURCE BUILD PYTHON OCTAVE_CLI
set -euo pipefail
src=$1
build=$2
python=$3
octave=$4
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cd "$tmp"
unset RTHS_DATA_DIR RTHS_ANALYSIS_DIR PYTHONPATH || true
fail=0
check() { if eval "$2"; then echo "ok: $1"; else echo "FAIL: $1"; fail=1; fi; }

# The build tree's reference: the quickstart's runs and one SMC run.
mkdir ref && (cd ref && "$build/rths" run "$src/studies/quickstart.toml" --progress none 2>/dev/null &&
              "$build/rths" export results/quickstart.h5 -o ../ref.csv)
"$build/rths" simulate --controller smc --case 2 --format json > ref-smc.json

# 1. A relocatable install tree.
cmake --install "$build" --prefix "$tmp/first" > install.log
mv "$tmp/first" "$tmp/moved"
P="$tmp/moved"
"$P/bin/rths" --version > version.txt
check "the moved rths loads its library from the tree" "grep -q '^library: $P/lib\$' version.txt"
check "... and its data and scripts" "grep -q '^data: $P/share/rths/data\$' version.txt && grep -q '^analysis scripts: $P/share/rths/analysis\$' version.txt"
check "the tree has the headers, the CMake package, the studies, the docs and the MATLAB package" \
  "[ -f '$P/include/rths/control/controller.hpp' ] && [ -f '$P/lib/cmake/rths/rthsConfig.cmake' ] && [ -f '$P/share/rths/studies/quickstart.toml' ] && [ -f '$P/share/doc/rths/model.md' ] && [ -f '$P/share/rths/matlab/+rths/simulate.m' ]"
mkdir tree && (cd tree && "$P/bin/rths" run "$P/share/rths/studies/quickstart.toml" --progress none 2>/dev/null &&
               "$P/bin/rths" export results/quickstart.h5 -o ../tree.csv)
check "the installed quickstart gives the build tree's runs, bit for bit" "cmp -s ref.csv tree.csv"
PYTHONPATH="$P/lib/python3/dist-packages" "$python" - "$P" ref-smc.json > py-tree.txt 2>&1 <<'PY' || true
import json, sys
import rths
assert rths.__file__.startswith(sys.argv[1]), rths.__file__
r = rths.simulate(controller="smc", case=2)
ref = json.load(open(sys.argv[2]))
assert r.status == "ok" and r.criteria["J4"] == ref["J4"], (r.status, r.criteria["J4"], ref["J4"])
print("python from the tree: J4", r.criteria["J4"])
PY
check "the Python package of the tree imports from it and gives rths simulate's J4 ($(tail -n1 py-tree.txt))" "grep -q 'python from the tree' py-tree.txt"
cp -r "$src/examples/feedforward-plugin" plugin && rm -rf plugin/build
cmake -S plugin -B plugin/build -DCMAKE_PREFIX_PATH="$P" > plugin.log 2>&1 && cmake --build plugin/build >> plugin.log 2>&1 || true
plugin_status=$("$P/bin/rths" simulate --controller plugin/build/libfeedforward_pi.so --format json 2>/dev/null |
                "$python" -c 'import json, sys; print(json.load(sys.stdin)["status"])' || echo none)
check "the example plug-in builds against the tree and runs ($plugin_status)" "[ '$plugin_status' = ok ]"
if [ -f "$P/share/rths/matlab/rths_mex.mex" ]; then
  "$octave" --no-gui --norc --quiet --eval "addpath('$P/share/rths/matlab'); r = rths.simulate('controller', 'smc', 'case', 2); printf('%.17g %s\n', r.J4, r.status);" > octave.txt 2>&1 || true
  ref_j4=$("$python" -c 'import json, sys; print("%.17g" % json.load(open(sys.argv[1]))["J4"])' ref-smc.json)
  check "octave-cli runs rths.simulate with the tree's matlab folder only ($(head -c 80 octave.txt))" "grep -q '^$ref_j4 ok' octave.txt"
else
  check "the tree has the MEX (build with octave and liboctave-dev)" "false"
fi

# 2. pip into a fresh venv.
"$python" -m venv --system-site-packages venv
RTHS_CMAKE_BUILD_DIR="$build" venv/bin/pip install --no-build-isolation --no-index "$src" > pip.log 2>&1 || true
check "pip install --no-build-isolation installs rths" "venv/bin/pip show rths > /dev/null 2>&1"
mkdir elsewhere && (cd elsewhere && ../venv/bin/python - ../ref-smc.json > ../py-pip.txt 2>&1 <<'PY' || true
import json, sys
import rths
assert "/venv/" in rths.__file__, rths.__file__
r = rths.simulate(controller="smc", case=2)
ref = json.load(open(sys.argv[1]))
assert r.status == "ok" and r.criteria["J4"] == ref["J4"], (r.status, r.criteria["J4"], ref["J4"])
print("python from the venv: J4", r.criteria["J4"])
PY
)
check "import rths from another folder and rths.simulate() ($(tail -n1 py-pip.txt))" "grep -q 'python from the venv' py-pip.txt"
(cd elsewhere && ../venv/bin/rths run "$src/studies/quickstart.toml" --progress none 2>/dev/null &&
 ../venv/bin/rths export results/quickstart.h5 -o ../pip.csv) || true
check "the venv's rths runs the quickstart to the build tree's bits" "cmp -s ref.csv pip.csv"
# The venv's rths runs a study holding a controller written in Python (librths_python.so is in
# the package): examples/python/pi_p_controller.py gives the built-in PI-P's J4 (column 12).
printf 'name = "py"\nseed = 2\nsamples = 2\ncases = [1]\nmotions = ["el-centro"]\noutput = "py.h5"\n[controllers.PI-P]\ntype = "pi-p"\n[controllers.PI-P-python]\ntype = "python"\nscript = "%s"\nclass = "PiP"\n' \
  "$src/examples/python/pi_p_controller.py" > elsewhere/py.toml
(cd elsewhere && ../venv/bin/rths run py.toml --progress none 2>/dev/null && ../venv/bin/rths export py.h5 -o ../py.csv) || true
j4_of() { awk -F, -v c="$1" 'NR > 1 && $2 == c {print $1, $12}' py.csv; }
check "the venv's rths runs a controller written in Python with the built-in's bits" \
  "[ -s py.csv ] && [ -n \"\$(j4_of PI-P)\" ] && [ \"\$(j4_of PI-P)\" = \"\$(j4_of PI-P-python)\" ]"
venv/bin/pip uninstall -y rths > uninstall.log 2>&1 || true
check "pip uninstall removes the package and the command" \
  "[ ! -e venv/bin/rths ] && ! (cd elsewhere && ../venv/bin/python -c 'import rths' 2>/dev/null) && [ -z \"\$(find venv -path '*site-packages/rths*' -print -quit)\" ]"
if [ "$fail" -ne 0 ]; then
  for f in install.log version.txt py-tree.txt plugin.log pip.log; do [ -f "$f" ] && { echo "--- $f"; tail -n 20 "$f"; }; done
  exit 1
fi
