#!/usr/bin/env bash
# The .osim reader's cost in the release wasm: the wasm built as `make build` builds it (cargo
# release, wasm-bindgen, wasm-opt -O3 from npm's binaryen), with the default features and without
# the feature `osim` (the exports osimMuscles, osimScenario, stoNames; LTO drops what no export
# reaches). Prints the raw bytes of both and their difference (issue 16: at most 30 KiB = 30720 B).
#
#   bash tools/size-osim.sh            (from the repository's root; two release builds, minutes)
#   KEEP=1 bash tools/size-osim.sh     (keep the two builds, for twiggy: their paths are printed)
set -euo pipefail
cd "$(dirname "$0")/.."
# (as the Makefile: npm's binaryen first; Debian's wasm-opt corrupts the output)
export PATH="$HOME/.cargo/bin:$PWD/node_modules/.bin:$PATH"
out=$(mktemp -d)
[ -n "${KEEP:-}" ] || trap 'rm -rf "$out"' EXIT

build() { # dir, extra cargo options
    local dir=$1
    shift
    wasm-pack --quiet build --target web --release --mode no-install --out-dir "$out/$dir" --no-pack . "$@" >&2
}
build with
build without --no-default-features --features wasm

with=$(stat -c %s "$out/with/hillsim_bg.wasm")
without=$(stat -c %s "$out/without/hillsim_bg.wasm")
cost=$((with - without))
printf 'with osim     %8d B\nwithout osim  %8d B\ncost          %8d B (%s KiB; budget 30720 B)\n' \
    "$with" "$without" "$cost" "$(awk "BEGIN { printf \"%.1f\", $cost / 1024 }")"
[ -z "${KEEP:-}" ] || echo "builds kept in $out/with and $out/without"
