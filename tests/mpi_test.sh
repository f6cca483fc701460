#!/usr/bin/env bash
# mpirun -np 1, 2 and 3 (oversubscribed) on a small study must give the threaded run's results.
# Usage: mpi_test.sh RTHS_EXECUTABLE MPIEXEC
set -euo pipefail
rths=$1
mpiexec=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
# OpenMPI refuses root unless told; CI runs as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
export OMPI_MCA_rmaps_base_oversubscribe=1 OMPI_MCA_btl_vader_single_copy_mechanism=none

cat > "$tmp/study.toml" <<TOML
name = "mpi-test"
seed = 17
samples = 4
cases = [1, 2]
motions = ["el-centro"]
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
TOML
"$rths" run "$tmp/study.toml" --threads 2 --progress none --output "$tmp/threads.h5"
"$rths" export "$tmp/threads.h5" -o "$tmp/threads.csv"
passed=0
for np in 1 2 3; do
  "$mpiexec" -np "$np" --oversubscribe "$rths" run "$tmp/study.toml" --threads 1 --progress none \
      --output "$tmp/mpi$np.h5" || fail "mpirun -np $np failed"
  "$rths" export "$tmp/mpi$np.h5" -o "$tmp/mpi$np.csv"
  cmp -s "$tmp/threads.csv" "$tmp/mpi$np.csv" || fail "mpirun -np $np differs from the threaded run"
  ls "$tmp"/mpi$np.shard-* >/dev/null 2>&1 && fail "rank shard files left behind for -np $np"
  passed=$((passed + 1))
done
echo "mpi test: $passed passed, 0 failed"
