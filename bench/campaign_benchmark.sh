#!/usr/bin/env bash
# campaign_benchmark: a campaign's throughput on 1 and 2 worker threads and on 2 MPI ranks of one
# thread each, measured back to back in one run, with the ratios and whether the three stored
# the same rows (wall-time columns aside). The targets: 2 threads at least 1.8x of 1, 2 ranks
# within 10% of 2 threads.
#   bash bench/campaign_benchmark.sh [RMPC_BINARY] [SPEC]
# defaults: build/release/runtime/cli/rmpc and examples/campaigns/default.toml.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
rmpc="$(realpath "${1:-$root/build/release/runtime/cli/rmpc}")"
spec="$(realpath "${2:-$root/examples/campaigns/default.toml}")"
[[ -x "$rmpc" ]] || { echo "campaign_benchmark: no rmpc binary at $rmpc: build it first" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# measure NAME WORKERS [LAUNCHER...]: one layout into its own store; prints its runs/s.
measure() {
  local name="$1" workers="$2"
  shift 2
  "$@" "$rmpc" campaign --spec "$spec" --out "$work/$name.sqlite" --csv "$work/$name.csv" \
    --workers "$workers" >"$work/$name.log" 2>&1 || { cat "$work/$name.log" >&2; exit 1; }
  sed -n 's/^ran \([0-9]*\) runs in \([0-9.]*\) s (\([0-9.]*\) runs\/s.*/\3/p' "$work/$name.log"
}
# The rows without the wall-time columns (the last four).
rows() { awk -F, -v OFS=, '{ NF -= 4; print }' "$work/$1.csv"; }

echo "campaign_benchmark: $spec with $rmpc on $(nproc) cores"
t1=$(measure threads1 1)
t2=$(measure threads2 2)
head -1 "$work/threads1.log"
echo "1 thread: $t1 runs/s; 2 threads: $t2 runs/s"
awk -v a="$t1" -v b="$t2" 'BEGIN { printf "2 threads / 1 thread: %.2fx (target >= 1.8)\n", b / a }'
same="$(cmp -s <(rows threads1) <(rows threads2) && echo yes || echo NO)"
echo "rows identical, 1 and 2 threads: $same"
if command -v mpirun >/dev/null; then
  m2=$(measure ranks2 1 mpirun --allow-run-as-root --oversubscribe -np 2)
  echo "2 MPI ranks of 1 thread: $m2 runs/s"
  awk -v a="$t2" -v b="$m2" 'BEGIN { printf "2 ranks / 2 threads: %.2fx (target >= 0.90)\n", b / a }'
  echo "rows identical, 2 threads and 2 ranks: $(cmp -s <(rows threads2) <(rows ranks2) && echo yes || echo NO)"
fi
