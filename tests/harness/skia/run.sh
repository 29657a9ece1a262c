#!/usr/bin/env bash
# Canvas fidelity against real Skia: renders every registered dweet's JavaScript with Node's
# @napi-rs/canvas and compares it with the Rust port (see README.md). Exits non-zero when a
# dweet's PSNR is below its threshold in config.json, or when the harness's own checks fail.
#
# Environment: DWEET_SKIA_PROFILE=debug|release (default debug: target/debug, built with cargo's test
#              profile, the build `cargo test` makes, so after `cargo test` nothing is rebuilt),
#              DWEET_SKIA_OUT=DIR (images; default target/skia), extra arguments go to compare.mjs
#              (e.g. --only default).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"

command -v node >/dev/null || { echo "tests/harness/skia: node (20.18+ or 22.8+) is required" >&2; exit 2; }
# The harness runs each dweet on an ordinary global object: vm.constants.DONT_CONTEXTIFY.
node -e 'process.exit(require("vm").constants?.DONT_CONTEXTIFY ? 0 : 1)' ||
  { echo "tests/harness/skia: node $(node --version) lacks vm.constants.DONT_CONTEXTIFY; 20.18+ or 22.8+ is required" >&2; exit 2; }

# npm dependencies, pinned to exact versions in package.json; no lock file is kept.
if [ ! -d "$here/node_modules/@napi-rs/canvas" ] || [ ! -d "$here/node_modules/pngjs" ]; then
  (cd "$here" && npm install --no-audit --no-fund --no-package-lock)
fi

profile="${DWEET_SKIA_PROFILE:-debug}"
# The dweet binary and examples/text_calls (canvas text, below), in one build: an example brings
# the dev-dependencies in, so the features cargo unifies, and with them the units, are those of
# `cargo test`. `--profile test` writes target/debug as `cargo test` does (a plain `cargo build`
# would compile the crate again in the dev profile and overwrite its binary there).
case "$profile" in
  debug) (cd "$root" && cargo build --profile test --bin dweet --example text_calls) ;;
  release) (cd "$root" && cargo build --release --bin dweet --example text_calls) ;;
  *) echo "tests/harness/skia: DWEET_SKIA_PROFILE must be debug or release, not $profile" >&2; exit 2 ;;
esac
target="${CARGO_TARGET_DIR:-$root/target}"
case "$target" in /*) ;; *) target="$root/$target" ;; esac
bin="$target/$profile/dweet"

# The harness's own semantics (clock, globals, canvas reset, self-drawImage, ...).
node --test --test-reporter=spec "$here/selftest.mjs"

out="${DWEET_SKIA_OUT:-$root/target/skia}"

# Canvas text: the same calls in Skia and in the Rust Context (text.mjs, examples/text_calls.rs).
text_rc=0
node "$here/text.mjs" --bin "$target/$profile/examples/text_calls" --out "$out/text" || text_rc=$?

node "$here/compare.mjs" --bin "$bin" --out "$out" --cases "$@" || exit $?
exit "$text_rc"
