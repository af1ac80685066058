#!/bin/sh
# run_fuzz.sh — `make fuzz` (docs/fuzzing.md §5): runs each libFuzzer target of the fuzz preset for
# FUZZ_SECONDS (default 120) of wall time, one after the other, under nice, and prints per target the
# executions, the coverage (cov: edges, ft: features), the corpus size and the crashes. New inputs go to
# <build>/work/<target>/ (kept between runs, so coverage accumulates; the committed corpus
# tests/fuzz/corpus/<target>/ is read, never written); findings are saved as <build>/findings/<target>/
# crash-*, timeout-*, oom-*, leak-* (libFuzzer's artifact_prefix). Exit 1 if any target found something.
# Usage: run_fuzz.sh <build dir> <target>...  (FUZZ_SECONDS, FUZZ_NICE=10, FUZZ_ARGS: more libFuzzer flags)
set -u
build=$1
shift
seconds=${FUZZ_SECONDS:-120}
niceness=${FUZZ_NICE:-10}
here=$(cd "$(dirname "$0")" && pwd)
# Readable stacks in a finding's report.
if [ -x /usr/lib/llvm-14/bin/llvm-symbolizer ]; then
  export ASAN_SYMBOLIZER_PATH=/usr/lib/llvm-14/bin/llvm-symbolizer
fi
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1${UBSAN_OPTIONS:+:$UBSAN_OPTIONS}"
summary=""
failed=0
for t in "$@"; do
  exe="$build/tests/fuzz/$t"
  [ -x "$exe" ] || { echo "run_fuzz: $exe not built"; exit 2; }
  # Longest input: fuzz_frames 512 B (about 20 frames: more executions, each as deep), fuzz_node 4 KB
  # (boot, arming and flight take about 40 iterations with a 50-byte sample each), fuzz_config 16 KB (the
  # largest shipped file is about 10 KB).
  case $t in
    fuzz_frames) max_len=512 ;;
    fuzz_config) max_len=16384 ;;
    *) max_len=4096 ;;
  esac
  work="$build/work/$t"
  findings="$build/findings/$t"
  mkdir -p "$work" "$findings"
  before=$(ls "$findings" | wc -l)
  log="$build/$t.log"
  echo "== $t: ${seconds} s (log $log)"
  start=$(date +%s)
  # -timeout: one input longer than 10 s is a hang; -rss_limit_mb: the machine is shared.
  nice -n "$niceness" "$exe" -max_total_time="$seconds" -max_len="$max_len" -timeout=10 -rss_limit_mb=2048 \
    -print_final_stats=1 -artifact_prefix="$findings/" ${FUZZ_ARGS:-} "$work" "$here/corpus/$t" >"$log" 2>&1
  rc=$?
  end=$(date +%s)
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  last=$(grep -E '^#[0-9]+' "$log" | grep 'cov:' | tail -1)
  cov=$(echo "$last" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
  ft=$(echo "$last" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')
  corp=$(echo "$last" | sed -n 's/.*corp: \([0-9]*\/[0-9A-Za-z]*\).*/\1/p')
  after=$(ls "$findings" | wc -l)
  crashes=$((after - before))
  if [ "$rc" -ne 0 ] || [ "$crashes" -ne 0 ]; then
    failed=1
    echo "   FOUND: exit $rc, $crashes new file(s) in $findings:"
    ls -t "$findings" | head -n "$((crashes > 0 ? crashes : 1))" | sed 's/^/     /'
    grep -m 3 -E 'FUZZ CHECK FAILED|ERROR: (Address|Undefined|libFuzzer)|runtime error' "$log" | sed 's/^/     /'
  fi
  line=$(printf '%-12s %6ss  execs %12s  (%s/s)  cov %6s  ft %6s  corpus %10s  crashes %s' \
    "$t" "$((end - start))" "${execs:-?}" "${rate:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$crashes")
  echo "   $line"
  summary="$summary$line
"
done
echo "== make fuzz summary (FUZZ_SECONDS=$seconds)"
printf '%s' "$summary"
if [ "$failed" -ne 0 ]; then
  echo "make fuzz: FAILED (findings in $build/findings/; reproduce: <target> <file>)"
  exit 1
fi
echo "make fuzz: no findings"
