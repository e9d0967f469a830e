#!/usr/bin/env bash
# Runs each fuzz target of `make fuzz` for a bounded time and prints one summary line per
# target (executions, coverage, corpus size). usage: run.sh BUILD_DIR SECONDS TARGET...
# SECONDS = 0 only replays the committed seed corpus once (-runs=0: the CI smoke run).
# Exits non-zero if any target crashed, leaked, hung or failed a check; its reproducer is in
# BUILD_DIR/artifacts/<target>/ and the log in BUILD_DIR/logs/<target>.log.
set -uo pipefail
build=$1 seconds=$2
shift 2
here="$(cd "$(dirname "$0")" && pwd)"
seeds_root="$here/corpus"
export LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}"
failed=()
for target in "$@"; do
  work="$build/corpus/$target" artifacts="$build/artifacts/$target/" log="$build/logs/$target.log"
  mkdir -p "$work" "$artifacts" "$(dirname "$log")"
  if [ "$seconds" -eq 0 ]; then
    limit=(-runs=0)
  else
    limit=(-max_total_time="$seconds")
  fi
  # -timeout: an input taking 10 s is a hang; -rss_limit_mb: the machine is shared.
  "$build/tests/fuzz/$target" "${limit[@]}" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts" "$work" "$seeds_root/$target" > "$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -oE 'cov: [0-9]+ ft: [0-9]+ corp: [0-9]+' "$log" | tail -1)
  printf '%-18s rc=%d execs=%s %s\n' "$target" "$rc" "${execs:-?}" "${cov:-}"
  if [ $rc -ne 0 ]; then
    failed+=("$target")
    grep -E 'ERROR|SUMMARY|fuzz_' "$log" | head -5
  fi
done
if [ ${#failed[@]} -ne 0 ]; then
  echo "fuzz: failures in ${failed[*]} (logs in $build/logs, reproducers in $build/artifacts)" >&2
  exit 1
fi
