#!/usr/bin/env bash
# Builds the libFuzzer targets (tests/fuzz, clang with ASan and UBSan) in
# BUILD_DIR and runs each over its seed corpus (tests/fuzz/corpus/TARGET)
# plus the corpus it has grown in BUILD_DIR/corpus/TARGET, until it has run
# --runs inputs or --seconds have passed, whichever comes first.
#
# Usage: scripts/fuzz.sh [--build-dir build-fuzz] [--seconds 60] [--runs 1000000]
#                        [--timeout 10] [--keep-corpus] [TARGET...]
#   --timeout      seconds one input may take before it counts as a hang (raise it
#                  when the machine is busy with other work, or slow inputs on a
#                  loaded machine read as hangs).
#   --keep-corpus  afterwards, merge each grown corpus into tests/fuzz/corpus/TARGET
#                  (minimised by libFuzzer's -merge=1), so the next run starts there.
#
# Findings (crashes, leaks, sanitizer reports, inputs over --timeout s, inputs over
# 2 GB of memory) are written to BUILD_DIR/findings/TARGET-*; the script exits
# 1 if there are any. One line per target: executions, seconds, corpus size,
# findings; the same as TSV in BUILD_DIR/fuzz-report.tsv.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
build_dir="$root/build-fuzz"
seconds=60
runs=1000000
timeout=10
keep=0
targets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --build-dir) build_dir="$(mkdir -p "$2" && cd "$2" && pwd)"; shift 2 ;;
    --seconds) seconds="$2"; shift 2 ;;
    --runs) runs="$2"; shift 2 ;;
    --timeout) timeout="$2"; shift 2 ;;
    --keep-corpus) keep=1; shift ;;
    -h|--help) sed -n '2,18p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
    *) targets+=("$1"); shift ;;
  esac
done
if ! command -v clang++ >/dev/null; then
  echo "fuzz.sh: clang++ not found (scripts/setup.sh installs clang and libclang-rt-14-dev)" >&2
  exit 2
fi
if [[ ${#targets[@]} -eq 0 ]]; then
  mapfile -t targets < <(cd "$root/tests/fuzz" && ls fuzz_*.cc | grep -v '_test\.cc$' | sed 's/\.cc$//')
fi

mkdir -p "$build_dir"
cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DEGOTWIN_FUZZ=ON -DEGOTWIN_BUILD_TESTS=OFF -DEGOTWIN_WITH_EGL=OFF > "$build_dir/cmake.log" || { cat "$build_dir/cmake.log" >&2; exit 1; }
cmake --build "$build_dir" --target "${targets[@]}"

report="$build_dir/fuzz-report.tsv"
printf 'target\texecutions\tseconds\tcorpus\tfindings\n' > "$report"
mkdir -p "$build_dir/findings"
status=0
for t in "${targets[@]}"; do
  seeds="$root/tests/fuzz/corpus/$t"
  grown="$build_dir/corpus/$t"
  mkdir -p "$grown" "$seeds"
  log="$build_dir/findings/$t.log"
  rm -f "$build_dir/findings/$t-"*  # this run's findings only
  start=$SECONDS
  # ASan's leak checker stays on; a finding stops the run (its input is kept).
  # fuzz_egodex runs in libFuzzer's fork mode, going on past the inputs that
  # hang HDF5 1.10.8 (the product bounds them: replay/log/isolated_read.h);
  # those are counted as hangs, apart from the findings.
  extra=()
  # It goes on past crashes and out-of-memory inputs too: HDF5 1.10.8 has
  # memory errors of its own on crafted files (contained by that child
  # process); each such input is replayed below and counted as HDF5's only
  # where its stack says so.
  if [[ $t == fuzz_egodex ]]; then extra=(-fork=1 -ignore_timeouts=1 -ignore_crashes=1 -ignore_ooms=1); fi
  set +e
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=1}" \
  LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$root/tests/fuzz/lsan.supp}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}" \
    "$build_dir/tests/fuzz/$t" -max_total_time="$seconds" -runs="$runs" -max_len=65536 -timeout="$timeout" -report_slow_units="$timeout" \
    -rss_limit_mb=2048 -print_final_stats=1 "${extra[@]}" -artifact_prefix="$build_dir/findings/$t-" "$grown" "$seeds" > "$log" 2>&1
  rc=$?
  set -e
  execs="$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)"
  # Fork mode prints no final stats: its last "#N: cov: ..." line counts them.
  [[ -n $execs ]] || execs="$(grep -oE '^#[0-9]+: cov' "$log" | tail -1 | grep -oE '[0-9]+' || echo 0)"
  hangs=0 hdf5=0
  found="$(ls "$build_dir/findings" | grep -c "^$t-" || true)"
  if [[ ${#extra[@]} -gt 0 ]]; then
    # Each crash, out-of-memory and timeout input is replayed: it is HDF5's
    # when the innermost frame of its report that is in libhdf5 or in our
    # code is in libhdf5 (a hang: where the alarm found it); the rest are ours.
    for art in "$build_dir/findings/$t-"{crash,oom,timeout}-*; do
      [[ -e $art ]] || continue
      first="$(timeout 120 "$build_dir/tests/fuzz/$t" -timeout="$timeout" -rss_limit_mb=2048 -malloc_limit_mb=2048 \
        "$art" 2>&1 | grep -E '^ +#[0-9]+ ' | grep -E 'libhdf5|egotwin::' | head -1 || true)"
      if [[ $first == *libhdf5* ]]; then
        case "$art" in *-timeout-*) hangs=$((hangs + 1)) ;; *) hdf5=$((hdf5 + 1)) ;; esac
      fi
    done
    found=$((found - hangs - hdf5))
    rc=0  # fork mode's own exit status counts what it ignored
  fi
  corpus="$(ls "$grown" | wc -l)"
  printf '%s\t%s\t%s\t%s\t%s\n' "$t" "$execs" "$((SECONDS - start))" "$corpus" "$found" >> "$report"
  printf 'fuzz.sh: %-20s %10s executions in %4s s, corpus %5s, findings %s%s%s\n' "$t" "$execs" \
    "$((SECONDS - start))" "$corpus" "$found" "$([[ $hangs -gt 0 || $hdf5 -gt 0 ]] && echo ", in HDF5: $hangs hangs, $hdf5 crashes or allocations")" \
    "$([[ $rc -ne 0 ]] && echo " (exit $rc: $log)")"
  if [[ $rc -ne 0 || $found -ne 0 ]]; then status=1; fi
  if [[ $keep -eq 1 ]]; then
    merged="$build_dir/corpus/$t.merged"
    rm -rf "$merged" && mkdir -p "$merged"
    "$build_dir/tests/fuzz/$t" -merge=1 -max_len=65536 -timeout=10 "$merged" "$seeds" "$grown" > "$log.merge" 2>&1 || true
    if [[ -n "$(ls "$merged")" ]]; then rm -rf "$seeds" && mv "$merged" "$seeds"; fi
  fi
done
exit $status
