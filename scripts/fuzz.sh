#!/usr/bin/env bash
# Runs hsgsim's libFuzzer targets (tests/fuzz, docs/fuzzing.md) for a given time each and
# reports, per target: inputs tried, corpus size, and the crashes, timeouts (hangs), leaks
# and out-of-memory inputs found (their files under <build>/fuzz-work/<target>/artifacts/).
# New corpus entries that add coverage are merged back into tests/fuzz/corpus/<target>/.
#
#   scripts/fuzz.sh [-t SECONDS] [-j JOBS] [-p PARALLEL] [-b BUILD] [-n] [TARGET...]
#     -t  seconds per target (default 60)
#     -j  libFuzzer worker processes per target (-fork; default 1)
#     -p  targets run at the same time (default 2: with -j 1, one core each of a 2-core machine)
#     -b  the fuzz build folder (default build/fuzz: cmake --preset fuzz), configured and built here when needed
#     -n  do not merge new entries back into tests/fuzz/corpus
#     TARGET  case units vtk vtu vtm flow_h5 checkpoint (default: all)
# Each input gets 10 s (-timeout) and 2048 MB (-rss_limit_mb, -malloc_limit_mb), leak
# detection is on (tests/fuzz/lsan.supp: the third-party leaks). Exit status 1 when anything
# was found.
set -euo pipefail
cd "$(dirname "$0")/.."

ALL=(case units vtk vtu vtm flow_h5 checkpoint)
SECONDS_PER=60 JOBS=1 PARALLEL=2 BUILD=build/fuzz MERGE=1
while getopts "t:j:p:b:nh" o; do
  case $o in
    t) SECONDS_PER=$OPTARG ;;
    j) JOBS=$OPTARG ;;
    p) PARALLEL=$OPTARG ;;
    b) BUILD=$OPTARG ;;
    n) MERGE=0 ;;
    *) sed -n '2,17p' "$0"; exit 2 ;;
  esac
done
shift $((OPTIND - 1))
TARGETS=("$@")
[[ ${#TARGETS[@]} -gt 0 ]] || TARGETS=("${ALL[@]}")
for t in "${TARGETS[@]}"; do
  [[ " ${ALL[*]} " == *" $t "* ]] || { echo "fuzz.sh: unknown target '$t'; allowed: ${ALL[*]}" >&2; exit 2; }
done

if [[ ! -f $BUILD/build.ninja ]]; then
  cmake --preset fuzz -B "$BUILD" >/dev/null
fi
cmake --build "$BUILD" -j2 --target "${TARGETS[@]/#/fuzz_}"

dict_of() {
  case $1 in
    case | units | vtk) echo "tests/fuzz/dict/$1.dict" ;;
    vtu | vtm) echo "tests/fuzz/dict/xml.dict" ;;
    *) echo "" ;;
  esac
}

# one target: a working corpus seeded from the repository's corpus and regressions
run_one() {
  local t=$1 work=$BUILD/fuzz-work/$1
  rm -rf "$work"
  mkdir -p "$work/corpus" "$work/artifacts" "$work/tmp"
  cp tests/fuzz/corpus/"$t"/* "$work/corpus/"
  if [[ -d tests/fuzz/regressions/$t ]]; then cp tests/fuzz/regressions/"$t"/* "$work/corpus/" 2>/dev/null || true; fi
  local dict args=()
  dict=$(dict_of "$t")
  [[ -n $dict ]] && args+=("-dict=$dict")
  # the structured HDF5 inputs and the VTK files of a multiblock need room; the rest stays small
  case $t in
    flow_h5 | checkpoint | vtm) args+=(-max_len=65536) ;;
    *) args+=(-max_len=16384) ;;
  esac
  export TMPDIR ASAN_OPTIONS UBSAN_OPTIONS LSAN_OPTIONS
  TMPDIR=$(realpath "$work/tmp")
  ASAN_OPTIONS=detect_leaks=1:symbolize=1:allocator_may_return_null=1  # a failed malloc returns NULL, as without ASan
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  LSAN_OPTIONS=suppressions=$(realpath tests/fuzz/lsan.supp):print_suppressions=0
  local common=(-timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=2048 -detect_leaks=1 -print_final_stats=1
                -artifact_prefix="$work/artifacts/" "${args[@]}")
  if [[ $JOBS -gt 1 ]]; then
    # fork mode: JOBS workers; a crash, hang, leak or OOM is saved and the campaign goes on
    "$BUILD/tests/fuzz/fuzz_$t" -fork="$JOBS" -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
      -max_total_time="$SECONDS_PER" "${common[@]}" "$work/corpus" >"$work/log" 2>&1 || true
  else
    # one worker: libFuzzer itself (twice the inputs per second of -fork=1, which restarts its
    # job every few seconds), started again after a finding until the time is used up
    local end=$((SECONDS + SECONDS_PER)) left
    : >"$work/log"
    while left=$((end - SECONDS)); [[ $left -gt 0 ]]; do
      "$BUILD/tests/fuzz/fuzz_$t" -max_total_time="$left" "${common[@]}" "$work/corpus" >"$work/run.log" 2>&1 || true
      cat "$work/run.log" >>"$work/log"
      if ! grep -q 'INITED' "$work/run.log"; then
        echo "fuzz.sh: $t stopped while reading its corpus: an input of the corpus or regressions has a finding" | tee -a "$work/log"
        break
      fi
    done
  fi
  if [[ $MERGE == 1 ]]; then
    "$BUILD/tests/fuzz/fuzz_$t" -merge=1 -timeout=10 -rss_limit_mb=2048 "${args[@]}" \
      "tests/fuzz/corpus/$t" "$work/corpus" >"$work/merge.log" 2>&1 || true
  fi
}

report() {
  local t=$1 work=$BUILD/fuzz-work/$1 execs corpus found
  if [[ $JOBS -gt 1 ]]; then
    # fork mode's status lines: "#<execs>: cov: .. corp: <n> exec/s: .. oom/timeout/crash: a/b/c time: ..s"
    execs=$(grep -E '^#[0-9]+: cov:' "$work/log" | tail -1 | sed -nE 's/^#([0-9]+):.*/\1/p')
  else
    # every run's final statistics
    execs=$(awk '/^stat::number_of_executed_units:/ {n += $2} END {print n + 0}' "$work/log")
  fi
  corpus=$(find "$work/corpus" -type f | wc -l)
  local crash timeout leak oom
  crash=$(find "$work/artifacts" -name 'crash-*' | wc -l)
  timeout=$(find "$work/artifacts" -name 'timeout-*' | wc -l)
  leak=$(find "$work/artifacts" -name 'leak-*' | wc -l)
  oom=$(find "$work/artifacts" -name 'oom-*' | wc -l)
  printf '%-11s execs %10s  corpus %5s  crashes %3s  timeouts %3s  leaks %3s  ooms %3s  (%s)\n' \
    "$t" "${execs:-?}" "$corpus" "$crash" "$timeout" "$leak" "$oom" "$work"
  found=$((crash + timeout + leak + oom))
  return $((found > 0))
}

pids=()
for t in "${TARGETS[@]}"; do
  run_one "$t" &
  pids+=($!)
  while [[ $(jobs -rp | wc -l) -ge $PARALLEL ]]; do sleep 1; done
done
wait "${pids[@]}" || true

status=0
echo "fuzz.sh: ${SECONDS_PER} s per target, -fork=$JOBS, $PARALLEL at a time"
for t in "${TARGETS[@]}"; do report "$t" || status=1; done
exit $status
