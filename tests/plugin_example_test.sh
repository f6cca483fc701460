#!/usr/bin/env bash
# Installs rths into a temporary prefix, builds the example plug-ins as separate CMake projects
# against it (outside rths's build tree), and runs them: a small campaign with the feedforward
# plug-in beside PI-P and SMC, and one simulation with the minimal plug-in.
# Usage: plugin_example_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >/dev/null
rths="$tmp/prefix/bin/rths"

for example in feedforward-plugin minimal-plugin; do
  cp -r "$src/examples/$example" "$tmp/$example"
  rm -rf "$tmp/$example/build" "$tmp/$example/results"
  cmake -S "$tmp/$example" -B "$tmp/$example/build" -DCMAKE_PREFIX_PATH="$tmp/prefix" -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$tmp/$example/build" >/dev/null
done
[ -f "$tmp/feedforward-plugin/build/libfeedforward_pi.so" ] || fail "feedforward plug-in not built"
[ -f "$tmp/minimal-plugin/build/libminimal.so" ] || fail "minimal plug-in not built"

# A small campaign: 3 plants, case 1, El Centro, the three controllers.
cat > "$tmp/feedforward-plugin/small.toml" <<TOML
name = "plugin-small"
seed = 4
samples = 2
cases = [1]
motions = ["el-centro"]
output = "$tmp/small.h5"
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
[controllers.FF-PI]
plugin = "build/libfeedforward_pi.so"
kp = 1.0
ki = 150.0
TOML
"$rths" run "$tmp/feedforward-plugin/small.toml" --progress none
"$rths" export "$tmp/small.h5" -o "$tmp/small.csv"
rows=$(grep -c ',FF-PI,1,el-centro,.*,ok,' "$tmp/small.csv") || true
[ "$rows" = 3 ] || fail "expected 3 ok FF-PI runs, found $rows"
# The feedforward controller tracks better than PI-P on the nominal plant (J2, column 10).
ff=$(awk -F, '$1==0 && $2=="FF-PI" {print $10}' "$tmp/small.csv")
pip=$(awk -F, '$1==0 && $2=="PI-P" {print $10}' "$tmp/small.csv")
awk -v a="$ff" -v b="$pip" 'BEGIN { exit !(a > 0 && a < b) }' || fail "FF-PI J2 $ff not below PI-P J2 $pip"

# The feedforward plug-in has a batched form: the campaign ran its three plants in one batch; each
# run replayed alone (the 1-lane path) gives the same J1-J9 to the last bit.
for sample in 0 1 2; do
  json=$("$rths" simulate --study "$tmp/feedforward-plugin/small.toml" --sample $sample --controller FF-PI --case 1 \
         --motion el-centro --format json)
  /usr/bin/python3 - "$tmp/small.csv" "$sample" "$json" <<'PY' || fail "FF-PI sample $sample: batched and alone differ"
import csv, json, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if r["sample"] == sys.argv[2] and r["controller"] == "FF-PI"]
one = json.loads(sys.argv[3])
assert len(rows) == 1
for j in range(1, 10):
    assert float(rows[0]["J%d" % j]) == float(one["J%d" % j]), (j, rows[0]["J%d" % j], one["J%d" % j])
PY
done

# The minimal plug-in through rths simulate, with a parameter and a history file.
out=$("$rths" simulate --controller "$tmp/minimal-plugin/build/libminimal.so" --param kp=2 --format json \
      --history "$tmp/min.h5")
echo "$out" | grep -q '"status": "ok"' || fail "minimal plug-in run not ok: $out"
[ -s "$tmp/min.h5" ] || fail "no history file"
if "$rths" simulate --controller "$tmp/minimal-plugin/build/libminimal.so" --param gain=2 2>"$tmp/err"; then
  fail "an unknown plug-in parameter was accepted"
fi
grep -q "unknown parameter 'gain'" "$tmp/err" || fail "unclear message: $(cat "$tmp/err")"
echo "plug-in example test: 1 passed, 0 failed"
