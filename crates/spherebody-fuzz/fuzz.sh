#!/usr/bin/env bash
# Coverage-guided fuzzing of every core target with libFuzzer (stable Rust: the sancov
# passes, no sanitizer). Usage: fuzz.sh SECONDS_PER_TARGET [TARGET ...]; with FUZZ_RUNS=N
# a target also stops after N executions.
# Findings (crashes, timeouts, out-of-memory inputs) are copied to target/fuzz-findings/;
# each run's corpus grows in target/fuzz-corpus/TARGET. Prints the executions per target.
set -euo pipefail
cd "$(dirname "$0")/../.."
seconds=${1:-60}
shift || true
host=$(rustc -vV | sed -n 's/host: //p')
export CARGO_TARGET_DIR=target/fuzz-build
RUSTFLAGS="-Cpasses=sancov-module -Cllvm-args=-sanitizer-coverage-level=4 -Cllvm-args=-sanitizer-coverage-inline-8bit-counters -Cllvm-args=-sanitizer-coverage-pc-table -Cllvm-args=-sanitizer-coverage-trace-compares --cfg fuzzing" \
  cargo build -q --locked --profile fuzz --target "$host" -p spherebody-fuzz --features libfuzzer --bin fuzz
cargo build -q --locked --profile fuzz -p spherebody-fuzz --bin seeds
bin=$CARGO_TARGET_DIR/$host/fuzz/fuzz
rm -rf target/fuzz-seeds && $CARGO_TARGET_DIR/fuzz/seeds target/fuzz-seeds
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=($(ls target/fuzz-seeds))
mkdir -p target/fuzz-findings target/fuzz-artifacts
status=0
# Past findings first, under overflow checks: each must now pass.
for d in crates/spherebody-fuzz/findings/*/; do
  t=$(basename "$d")
  SPHEREBODY_FUZZ_TARGET=$t "$bin" "$d"* >"target/fuzz-artifacts/replay-$t.log" 2>&1 || { echo "finding in $d breaks $t again"; status=1; }
done
printf '%-18s %12s %8s %s\n' target executions seconds result
for t in "${targets[@]}"; do
  rm -rf "target/fuzz-artifacts/$t"
  mkdir -p "target/fuzz-corpus/$t" "target/fuzz-artifacts/$t"
  log=target/fuzz-artifacts/$t.log
  if SPHEREBODY_FUZZ_TARGET=$t "$bin" -max_total_time="$seconds" ${FUZZ_RUNS:+-runs=$FUZZ_RUNS} -max_len=65536 -rss_limit_mb=2048 -timeout=10 \
       -artifact_prefix="target/fuzz-artifacts/$t/" -print_final_stats=1 "target/fuzz-corpus/$t" "target/fuzz-seeds/$t" >"$log" 2>&1; then
    result=ok
  else
    result="FOUND: $(ls target/fuzz-artifacts/$t | head -1)"
    cp target/fuzz-artifacts/$t/* target/fuzz-findings/ 2>/dev/null || true
    status=1
  fi
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  printf '%-18s %12s %8s %s\n' "$t" "${runs:-?}" "$seconds" "$result"
done
exit $status
