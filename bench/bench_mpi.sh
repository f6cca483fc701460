#!/usr/bin/env bash
# Campaign throughput over MPI ranks: runs/s of a small study on 1 and 2 ranks (one thread each).
# Usage: bench/bench_mpi.sh [BUILD_DIR (default build)] [samples (default 24)]
set -euo pipefail
build=${1:-build}
samples=${2:-24}
rths="$(cd "$build" && pwd)/rths"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
cat > "$tmp/bench.toml" <<TOML
name = "bench-mpi"
seed = 3
samples = $((samples - 1))
cases = [1]
motions = ["el-centro"]
[controllers.PI-P]
type = "pi-p"
[controllers.SMC]
type = "smc"
TOML
runs=$((samples * 2))
rate1=""
for np in 1 2; do
  start=$(date +%s.%N)
  mpirun -np "$np" "$rths" run "$tmp/bench.toml" --threads 1 --progress none --output "$tmp/r$np.h5" 2>/dev/null
  end=$(date +%s.%N)
  rate=$(awk -v r="$runs" -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", r / (b - a) }')
  if [ -z "$rate1" ]; then rate1=$rate; extra=""; else
    extra=$(awk -v a="$rate" -v b="$rate1" 'BEGIN { printf "  (speed-up %.2fx)", a / b }'); fi
  echo "$np rank(s): $runs runs = $rate runs/s (wall clock, including MPI start-up and the merge)$extra"
done
