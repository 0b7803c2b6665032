#!/usr/bin/env bash
# Instructions per run (callgrind; deterministic, so comparable across hosts and sessions):
#   bash tools/instructions.sh [PRESET[:summary] ...]
# Each case is counted at 10 runs and at 0 runs of examples/instructions.rs; the difference over
# 10 is one run's instructions (the start-up and the preset's parsing cancel out).
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example instructions -q
BIN=target/release/examples/instructions
CASES=("$@")
[ ${#CASES[@]} -gt 0 ] || CASES=(assignment-part1 assignment-part2 assignment-part2:summary millard-isometric millard-suspended)
count() { valgrind --tool=callgrind --callgrind-out-file=/dev/null "$BIN" "$1" "$2" 2>&1 | sed -n 's/.*Collected : \([0-9]*\).*/\1/p'; }
printf '%-28s %14s\n' case instructions/run
for c in "${CASES[@]}"; do
  a=$(count "$c" 10); b=$(count "$c" 0)
  printf '%-28s %14d\n' "$c" $(( (a - b) / 10 ))
done
