#!/usr/bin/env bash
# A time-boxed libFuzzer run of restir_fuzz_scene over the seed corpus:
#   fuzz/run_smoke.sh <fuzzer binary> <seconds> <scratch folder>
# New inputs go to <scratch>/corpus (emptied first), crash reproducers to <scratch>/. Exit code:
# 0 no finding, 77 the fuzzer is not built (ctest: skipped), 1 a finding (crash, sanitizer report,
# leak, timeout or memory limit; libFuzzer's own default, 77, would read as skipped).
set -euo pipefail
fuzzer="$1"
seconds="$2"
scratch="$3"
here="$(cd "$(dirname "$0")" && pwd)"
data="$here/../tests/data"
if [ ! -x "$fuzzer" ]; then
  echo "skipped: $fuzzer is not built (scripts/test builds the sanitizer build first)"
  exit 77
fi
rm -rf "$scratch/corpus"
mkdir -p "$scratch/corpus"
exec "$fuzzer" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
  -error_exitcode=1 -timeout_exitcode=1 \
  -dict="$here/gltf.dict" -artifact_prefix="$scratch/" \
  "$scratch/corpus" "$data/gltf" "$data/malformed" "$data/hostile"
