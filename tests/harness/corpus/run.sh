#!/usr/bin/env bash
# The corpus against real Skia (see README.md): runs a deterministic sample of the dweet corpus in
# Node with @napi-rs/canvas (node_run.mjs), then, when the dweet binary has `capture --js`, the
# same dweets through our engine (ours_run.mjs), and compares their raw frames (compare.mjs).
#
# Usage: tests/harness/corpus/run.sh [SAMPLE]   SAMPLE = how many dweets, spread evenly over the corpus
#                                       (default 40), or "all"
# Environment: DWEET_CORPUS_FRAMES (120), DWEET_CORPUS_PNG_FRAMES (0,30,60,119), DWEET_CORPUS_SEED (0),
#              DWEET_CORPUS_OUT (target/corpus), DWEET_CORPUS_BIN (default: target/release/dweet or
#              target/debug/dweet, the first that has capture --js), DWEET_CORPUS_JOBS (1),
#              DWEET_CORPUS (the corpus file; default ../shared/dweets-corpus.json beside the repo).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"

sample="${1:-40}"
case "$sample" in
  all) sample_args=() ;;
  ''|*[!0-9]*) echo "tests/harness/corpus/run.sh: SAMPLE must be a number of dweets or \"all\", not \"$sample\"" >&2; exit 2 ;;
  *) sample_args=(--sample "$sample") ;;
esac
frames="${DWEET_CORPUS_FRAMES:-120}"
png="${DWEET_CORPUS_PNG_FRAMES:-0,30,60,119}"
seed="${DWEET_CORPUS_SEED:-0}"
jobs="${DWEET_CORPUS_JOBS:-1}"
out="${DWEET_CORPUS_OUT:-$root/target/corpus}"

command -v node >/dev/null || { echo "tests/harness/corpus: node (20.18+ or 22.8+) is required" >&2; exit 2; }
node -e 'process.exit(require("vm").constants?.DONT_CONTEXTIFY ? 0 : 1)' ||
  { echo "tests/harness/corpus: node $(node --version) lacks vm.constants.DONT_CONTEXTIFY; 20.18+ or 22.8+ is required" >&2; exit 2; }

# The npm packages are tests/harness/skia's (same pinned versions), installed there once; no lock file.
skia="$root/tests/harness/skia"
if [ ! -d "$skia/node_modules/@napi-rs/canvas" ] || [ ! -d "$skia/node_modules/pngjs" ]; then
  (cd "$skia" && npm install --no-audit --no-fund --no-package-lock)
fi

# The harness's own semantics first.
mkdir -p "$out"
node "$here/selftest.mjs" > "$out/selftest.log" 2>&1 || { cat "$out/selftest.log"; echo "tests/harness/corpus: selftest.mjs failed" >&2; exit 1; }
echo "tests/harness/corpus: selftest.mjs passed ($(grep -c '^ok ' "$out/selftest.log") checks)"

common=("${sample_args[@]}" --frames "$frames" --png-frames "$png" --seed "$seed" --jobs "$jobs")
node "$here/node_run.mjs" "${common[@]}" --out "$out/node" --quiet

# Our engine: the first binary that can run a dweet's JavaScript.
bin="${DWEET_CORPUS_BIN:-}"
if [ -z "$bin" ]; then
  for b in "$root/target/release/dweet" "$root/target/debug/dweet"; do
    if [ -x "$b" ] && "$b" capture --help 2>/dev/null | grep -q -- '--js'; then bin="$b"; break; fi
  done
fi
if [ -z "$bin" ]; then
  echo "tests/harness/corpus: no target/{release,debug}/dweet with 'capture --js' (build it with the JS engine, or set DWEET_CORPUS_BIN); Node reference only, no comparison"
  exit 0
fi
node "$here/ours_run.mjs" --bin "$bin" --browser node20 "${common[@]}" --out "$out/ours"   # Node is V8: node20 Math
exec node "$here/compare.mjs" --ours "$out/ours" --node "$out/node" --json "$out/compare.json"
