#!/usr/bin/env bash
# The test command (README, .ci/run): sets up, then runs every stage in scripts/stages/ in order,
# or only the named ones:  scripts/test.sh [native] [consumer] [sanitize] [fuzz] [wasm] [browser]
# A stage is a script scripts/stages/NN-name.sh; add a file there to add a stage.
set -euo pipefail
cd "$(dirname "$0")/.."
export S2M_ROOT=$PWD
export JOBS=${JOBS:-$(nproc)}

scripts/setup.sh

want=("$@")
status=0
summary=()
failed_logs=()
start_all=$(date +%s)
for stage in scripts/stages/[0-9][0-9]-*.sh; do
  name=$(basename "$stage" .sh); name=${name#[0-9][0-9]-}
  if [ ${#want[@]} -gt 0 ] && [[ ! " ${want[*]} " =~ " ${name} " ]]; then continue; fi
  echo "=== stage: $name" >&2
  t0=$(date +%s)
  log=build-logs/$name.log
  mkdir -p build-logs
  if bash "$stage" 2>&1 | tee "$log"; then
    echo "=== stage: $name passed ($(( $(date +%s) - t0 )) s)" >&2
    summary+=("$name passed ($(( $(date +%s) - t0 )) s)")
  else
    echo "=== stage: $name FAILED ($(( $(date +%s) - t0 )) s)" >&2
    summary+=("$name FAILED ($(( $(date +%s) - t0 )) s)")
    failed_logs+=("$log")
    status=1
  fi
done
# Repeated at the end, where a log's tail shows it: the failed stages' last lines, then the summary.
for log in "${failed_logs[@]}"; do
  echo "=== the end of $log:" >&2
  tail -n 40 "$log" | grep -v "Passed" >&2 || true
done
for line in "${summary[@]}"; do echo "=== $line" >&2; done
echo "=== all stages: $([ $status -eq 0 ] && echo passed || echo FAILED) in $(( $(date +%s) - start_all )) s" >&2
exit $status
