#!/usr/bin/env bash
# The corpus speed table against headless Chromium (docs/performance.md, "JavaScript speed
# against Chromium"): every 16th corpus dweet (61 of 971) timed in Chromium and in ours
# (`dweet bench --code ... --json`, release build), one after the other; see speed.mjs.
#
# Usage: tests/harness/browser/speed.sh [EVERY=16] [more speed.mjs flags]
# Environment: DWEET_SPEED_BIN (default target/release/dweet, built if missing),
#              DWEET_SPEED_OUT (target/speed), DWEET_CORPUS (the corpus file).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
every="${1:-16}"
shift || true
case "$every" in
  ''|*[!0-9]*) echo "speed.sh: EVERY must be a whole number, not \"$every\"" >&2; exit 2 ;;
esac
[ -d "$here/node_modules/playwright-core" ] || (cd "$here" && npm install --no-audit --no-fund --no-package-lock)
bin="${DWEET_SPEED_BIN:-$root/target/release/dweet}"
[ -x "$bin" ] || (cd "$root" && cargo build --release --bin dweet)
exec node "$here/speed.mjs" --bin "$bin" --every "$every" --out "${DWEET_SPEED_OUT:-$root/target/speed}" "$@"
