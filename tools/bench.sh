#!/usr/bin/env bash
# hillsim benchmarks (issue 5): `make bench` runs this after `make build`.
# Writes the raw results to target/bench/*.json and the report to BENCHMARKS.md.
#
#   bash tools/bench.sh            # everything (about 5-8 minutes on 2 cores)
#   BENCH_QUICK=1 bash tools/bench.sh   # fewer rounds, for trying the scripts
#
# Steps: machine facts; criterion (native core); wasm vs plain JS vs native in one Node process
# (+ scaling); OpenSim 4.6 at matched accuracy (pip install opensim if missing; skipped with a
# note if that fails); size; page latency in headless Chromium (skipped with a note if the page
# or its marks are not there); then tools/bench-report.py writes BENCHMARKS.md.
# A step that fails is recorded in target/bench/steps.json and the report says so; the others run.
set -uo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
OUT=target/bench
mkdir -p "$OUT"
QUICK=${BENCH_QUICK:-}
QFLAG=${QUICK:+--quick}
START=$(date +%s)
: > "$OUT/steps.tsv"

step() { # step NAME COMMAND...: run, log to $OUT/NAME.log, record status and duration
  local name=$1; shift
  local t0=$(date +%s)
  echo "== $name: $*"
  "$@" 2>&1 | tee "$OUT/$name.log"
  local rc=${PIPESTATUS[0]}
  printf '%s\t%s\t%s\n' "$name" "$rc" "$(( $(date +%s) - t0 ))" >> "$OUT/steps.tsv"
  [ "$rc" = 0 ] || echo "!! $name failed (exit $rc); see $OUT/$name.log"
  return 0
}

# ---- machine ------------------------------------------------------------------------------------
version() { "$@" 2>/dev/null | head -n1 | tr -d '\r' || true; }
CHROMIUM_VERSION=$(/usr/bin/chromium --version 2>/dev/null | grep -o 'Chromium [0-9.]*' | head -n1)
python3 - "$OUT/machine.json" <<EOF
import json, os, platform, subprocess, sys
def cpu():
    for line in open('/proc/cpuinfo'):
        if line.startswith('model name'):
            return line.split(':', 1)[1].strip()
    return platform.processor()
mem = next((l.split()[1] for l in open('/proc/meminfo') if l.startswith('MemTotal')), '?')
json.dump({
    'date': subprocess.run(['date', '-u', '+%Y-%m-%d %H:%M UTC'], capture_output=True, text=True).stdout.strip(),
    'git': subprocess.run(['git', 'rev-parse', '--short', 'HEAD'], capture_output=True, text=True).stdout.strip(),
    'git_dirty': bool(subprocess.run(['git', 'status', '--porcelain', '--untracked-files=no'], capture_output=True, text=True).stdout.strip()),
    'nproc': os.cpu_count(),
    'cpu': cpu(),
    'mem_kib': mem,
    'kernel': platform.release(),
    'load_start': os.getloadavg(),
    'rustc': """$(version rustc --version)""",
    'cargo': """$(version cargo --version)""",
    'node': """$(version node --version)""",
    'chromium': """$CHROMIUM_VERSION""",
    'wasm_pack': """$(version wasm-pack --version)""",
    'wasm_bindgen': """$(version wasm-bindgen --version)""",
    'wasm_opt': """$(version wasm-opt --version)""",
    'python': """$(version python3 --version)""",
    'quick': bool("""$QUICK"""),
}, open(sys.argv[1], 'w'), indent=1)
EOF
cat "$OUT/machine.json"

# ---- 1. native core (criterion) -------------------------------------------------------------------
CRIT_START=$(date +%s)
echo "$CRIT_START" > "$OUT/criterion_start"
if [ -n "$QUICK" ]; then
  step criterion cargo bench --bench core -- --warm-up-time 0.2 --measurement-time 0.5
else
  step criterion cargo bench --bench core
fi
# the bench binary, for its timing mode (native twin of the wasm loops)
BENCH_BIN=$(cargo bench --bench core --no-run --message-format=json 2>/dev/null \
  | python3 -c 'import sys, json
for line in sys.stdin:
    try: m = json.loads(line)
    except ValueError: continue
    if m.get("reason") == "compiler-artifact" and m.get("executable") and m["target"]["name"] == "core": print(m["executable"])' | tail -n1)
echo "bench binary: ${BENCH_BIN:-not found}"
export HILLSIM_BENCH_BIN="$BENCH_BIN"
step cli cargo build --release --bin hillsim

# ---- 2 + 6. wasm vs plain JS vs native, scaling ------------------------------------------------
step wasm node tools/bench-wasm.mjs --native "$BENCH_BIN" --out "$OUT/wasm.json" $QFLAG
# maps (issue 17): per point against the bare JS loop, call fixed costs, Millard tolerance, native threads
step map node tools/bench-map.mjs --cli target/release/hillsim --out "$OUT/map.json" $QFLAG
# the cost estimate's native seconds against measured runs (a timed test, so not in make test)
step estimate cargo test --release --test estimate -- --ignored --nocapture
step huxley node tools/bench-huxley.mjs --out "$OUT/huxley.json"

# ---- 3. OpenSim ---------------------------------------------------------------------------------
if ! python3 -c 'import opensim' >/dev/null 2>&1; then
  echo "== opensim: not importable; trying pip install opensim"
  python3 -m pip install --quiet opensim > "$OUT/pip-opensim.log" 2>&1 || echo "pip install opensim failed (see $OUT/pip-opensim.log); OpenSim timings will come from the sims JSON"
fi
step opensim python3 tools/bench-opensim.py --hillsim target/release/hillsim --native "$BENCH_BIN" --out "$OUT/opensim.json" $QFLAG

# ---- 5. size ------------------------------------------------------------------------------------
if [ -f tools/build-dist.mjs ]; then
  step dist make -s dist
fi
step size node tools/bench-size.mjs --out "$OUT/size.json"

# ---- 4. page ------------------------------------------------------------------------------------
step page node tools/bench-page.mjs --out "$OUT/page.json" $QFLAG
step map-page node tools/bench-map-page.mjs --out "$OUT/map-page.json" $QFLAG

# ---- report -------------------------------------------------------------------------------------
python3 -c "import os, json; m = json.load(open('$OUT/machine.json')); m['load_end'] = os.getloadavg(); m['total_s'] = $(date +%s) - $START; json.dump(m, open('$OUT/machine.json', 'w'), indent=1)"
python3 tools/bench-report.py --dir "$OUT" --out BENCHMARKS.md
echo "bench: done in $(( $(date +%s) - START )) s; see BENCHMARKS.md"
