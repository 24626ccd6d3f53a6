#!/usr/bin/env bash
# Runs the scenario fuzzer (issue 18; docs/reliability.md, "The fuzzer") for a bounded time and
# fails on any finding: a crash, a sanitizer report, a leak, an input slower than 30 s, more than
# 2 GB of memory, or a broken contract of fuzz_scenario.cpp.
#   [FUZZ_SEED=N] [FUZZ_JOBS=J] run_fuzzer.sh FUZZER SOURCE_DIR SECONDS [WORK_DIR]
# FUZZ_SEED fixes libFuzzer's random seed (CI uses 1, so that a CI run repeats the inputs a local
# run of the same length has passed); unset or 0: a new seed every run (local campaigns).
# FUZZ_JOBS > 1 fuzzes in libFuzzer's fork mode with that many worker processes sharing one corpus
# (CI: 2 workers for 90 s, the CPU time of one process for 180 s and more executions); a crash, a
# leak, a timeout or an out-of-memory still ends the run as a finding. With several workers the
# inputs depend on their timing as well as on the seed.
# The seed corpus is every shipped scenario (configs/), every malformed one (tests/cli/bad) and the
# regression inputs (tests/fuzz/regressions: each finding, once fixed, goes there). The corpus the
# run grows and any crash file stay in WORK_DIR (default: a temporary directory, removed).
set -euo pipefail
fuzzer=$(realpath "$1"); src=$(realpath "$2"); seconds=$3
work=${4:-}
if [ -z "$work" ]; then work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi
mkdir -p "$work/corpus" "$work/seeds" "$work/artifacts"
find "$src/configs" "$src/tests/cli/bad" "$src/tests/fuzz/regressions" -type f \( -name '*.yaml' -o -name '*.txt' \) \
  -exec cp {} "$work/seeds/" \;
# A dictionary of the scenario's keys and values, so that mutations speak the schema.
grep -rhoE '^[[:space:]-]*[a-z_][a-z0-9_]*:' "$src/configs" "$src/tests/cli/bad" | sed -E 's/^[[:space:]-]*//' |
  sort -u | sed 's/.*/"&"/' >"$work/keys.dict"
for v in dmc mpc laguerre lqr rhlq pid path_mpc step ramp table sum exponential turbulence state_space \
  transfer_function .inf -.inf true false null "[]" "{}" 1e300 -0 0x10 "'" '"' "&a" "*a" "<<" "---" "..."; do
  printf '"%s"\n' "$(printf '%s' "$v" | sed 's/\\/\\\\/g; s/"/\\"/g')"
done >>"$work/keys.dict"
# Relative table paths in the seeds are relative to configs/.
cd "$src/configs"
log=$work/fuzz.log
jobs=${FUZZ_JOBS:-1}
fork=()
if [ "$jobs" -gt 1 ]; then fork=(-fork="$jobs" -ignore_crashes=0 -ignore_timeouts=0 -ignore_ooms=0); fi
set +e
ASAN_OPTIONS=detect_leaks=1:allocator_may_return_null=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  "$fuzzer" "$work/corpus" "$work/seeds" -dict="$work/keys.dict" -max_total_time="$seconds" -timeout=30 -report_slow_units=30 \
  -rss_limit_mb=2048 -malloc_limit_mb=2048 -max_len=8192 -print_final_stats=1 \
  -artifact_prefix="$work/artifacts/" -seed="${FUZZ_SEED:-0}" "${fork[@]}" >"$log" 2>&1
rc=$?
set -e
if [ "$jobs" -gt 1 ]; then
  # fork mode: the parent's last status line (#executions: cov, corpus, exec/s, oom/timeout/crash)
  grep -E '^#[0-9]+: cov:' "$log" | tail -n 1 || true
else
  grep -E '^stat::(number_of_executed_units|average_exec_per_sec|peak_rss_mb)' "$log" || true
fi
tail -n 3 "$log"
if [ $rc -ne 0 ] || [ -n "$(ls -A "$work/artifacts")" ]; then
  echo "FUZZER FINDING (exit $rc); the input is in $work/artifacts:"
  ls -l "$work/artifacts"
  grep -E -m 20 'ERROR|FINDING|SUMMARY|terminate|what\(\)' "$log" || tail -n 60 "$log"
  for f in "$work/artifacts"/*; do [ -f "$f" ] && { echo "--- $f"; head -c 2000 "$f"; echo; }; done
  exit 1
fi
echo "fuzzer: no finding in ${seconds} s"
