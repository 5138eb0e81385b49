#!/usr/bin/env bash
# Runs a binary of the sanitizer build (build-sanitize/) with its arguments; exit code 77 (ctest:
# skipped) when it has not been built: scripts/test builds it, scripts/test --sanitize too.
set -euo pipefail
binary="$1"
shift
if [ ! -x "$binary" ]; then
  echo "skipped: $binary is not built (scripts/test builds the sanitizer build first)"
  exit 77
fi
exec "$binary" "$@"
