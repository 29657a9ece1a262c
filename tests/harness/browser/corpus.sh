#!/usr/bin/env bash
# The corpus against real Chromium (docs/browsers.md): a deterministic sample of the dweet corpus
# run in headless Chromium on the site's page (corpus_run.mjs), the same dweets through our
# engine (tests/harness/corpus/ours_run.mjs, `dweet capture --js`, default chromium profile), and their
# raw frames compared (tests/harness/corpus/compare.mjs, Chromium as the reference).
#
# Usage: tests/harness/browser/corpus.sh [SAMPLE]   SAMPLE dweets spread evenly (default 24) or "all"
# Environment: DWEET_CORPUS_BIN (default target/release/dweet, else target/debug/dweet),
#              DWEET_CORPUS_OUT (target/corpus-browser), DWEET_CORPUS (the corpus file),
#              DWEET_BROWSER_MIN_MEDIAN / DWEET_BROWSER_MIN_SHARE30 (the gates: see below),
#              DWEET_CORPUS_JOBS (1: dweets run at a time, in Chromium and in our engine).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
sample="${1:-24}"
case "$sample" in
  all) sample_args=() ;;
  ''|*[!0-9]*) echo "corpus.sh: SAMPLE must be a number of dweets or \"all\", not \"$sample\"" >&2; exit 2 ;;
  *) sample_args=(--sample "$sample") ;;
esac
out="${DWEET_CORPUS_OUT:-$root/target/corpus-browser}"
[ -d "$here/node_modules/playwright-core" ] || (cd "$here" && npm install --no-audit --no-fund --no-package-lock)
[ -d "$root/tests/harness/skia/node_modules/pngjs" ] || (cd "$root/tests/harness/skia" && npm install --no-audit --no-fund --no-package-lock)
bin="${DWEET_CORPUS_BIN:-}"
if [ -z "$bin" ]; then
  for b in "$root/target/release/dweet" "$root/target/debug/dweet"; do
    if [ -x "$b" ]; then bin="$b"; break; fi
  done
fi
if [ -z "$bin" ]; then
  (cd "$root" && cargo build --release --bin dweet)
  bin="$root/target/release/dweet"
fi
jobs="${DWEET_CORPUS_JOBS:-1}"
node "$here/corpus_run.mjs" "${sample_args[@]}" --jobs "$jobs" --out "$out/chromium" --quiet
node "$root/tests/harness/corpus/ours_run.mjs" --bin "$bin" "${sample_args[@]}" --jobs "$jobs" --out "$out/ours"
# The gates of the CI sample, from the measured figures (docs/browsers.md): a regression in
# either engine's agreement with Chromium fails the run.
exec node "$root/tests/harness/corpus/compare.mjs" --ours "$out/ours" --node "$out/chromium" --json "$out/compare.json" \
  --min-median "${DWEET_BROWSER_MIN_MEDIAN:-40}" --min-share30 "${DWEET_BROWSER_MIN_SHARE30:-75}"
