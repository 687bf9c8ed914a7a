#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang-14, ASan + UBSan) in ./build-asan, the sanitizer build that
# scripts/sanitize.sh's unit tests use too (scripts/sanitized_build.sh), and runs each one for a
# bounded time on a scratch copy of its seed corpus (fuzz/corpus/<target>/ is never written). Exits
# non-zero if any target crashes, hangs, leaks or breaks its contract, and prints the reproducer path.
#
#   NCSFM_FUZZ_SECONDS   seconds per target (default 20)
#   NCSFM_FUZZ_TARGETS   space-separated subset of the targets (default: all in <build dir>/fuzz/fuzzers.txt)
#   NCSFM_FUZZ_MAX_LEN   -max_len in bytes (default 4096)
#   NCSFM_FUZZ_FORK      libFuzzer -fork=N worker processes (default 0: one in-process run)
#   NCSFM_FUZZ_BUILD_DIR build directory (default: NCSFM_ASAN_BUILD_DIR, else build-asan); reproducers go to
#                        <build dir>/fuzz-artifacts/
#   NCSFM_JOBS           build parallelism (default 2; read by scripts/sanitized_build.sh)
# Reproduce a crash:  ./build-asan/fuzz/fuzz_<target> <reproducer>   (NCSFM_FUZZ_VERBOSE=1 prints the
# decoded rays for the decoder-driven targets).
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_PER_TARGET=${NCSFM_FUZZ_SECONDS:-20}
MAX_LEN=${NCSFM_FUZZ_MAX_LEN:-4096}
BUILD_DIR=${NCSFM_FUZZ_BUILD_DIR:-${NCSFM_ASAN_BUILD_DIR:-build-asan}}
FORK=${NCSFM_FUZZ_FORK:-0}

# Nothing to compile when scripts/sanitize.sh has just built the same directory.
bash scripts/sanitized_build.sh "$BUILD_DIR" ncsfm_fuzzers

if [ -n "${NCSFM_FUZZ_TARGETS:-}" ]; then
  read -r -a targets <<< "$NCSFM_FUZZ_TARGETS"
else
  mapfile -t targets < <(grep -v '^$' "$BUILD_DIR/fuzz/fuzzers.txt")
fi
artifacts="$PWD/$BUILD_DIR/fuzz-artifacts"
mkdir -p "$artifacts"
# Scratch space on tmpfs when there is one: the readers' round trips write files and fsync them.
scratch_base=/tmp
[ -d /dev/shm ] && [ -w /dev/shm ] && scratch_base=/dev/shm
work=$(mktemp -d "$scratch_base/ncsfm-fuzz.XXXXXX")
trap 'rm -rf "$work"' EXIT
mkdir -p "$work/tmp"
export TMPDIR="$work/tmp"

# Sanitizer reports abort (so libFuzzer saves the input); leaks are checked; no core files.
export ASAN_OPTIONS="abort_on_error=1:detect_leaks=1:disable_coredump=1:${ASAN_OPTIONS:-}"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:${UBSAN_OPTIONS:-}"
# The binary seeds of the decoder-driven targets are generated (deterministically) into the scratch corpus;
# fuzz/corpus/ holds the text seeds and the reproducers that fuzzing found.
python3 fuzz/make_binary_seeds.py "$work"
failed=()
for t in "${targets[@]}"; do
  binary="$BUILD_DIR/fuzz/fuzz_$t"
  [ -x "$binary" ] || { echo "fuzz: no target '$t' (built: $(tr '\n' ' ' < "$BUILD_DIR/fuzz/fuzzers.txt"))"; exit 2; }
  corpus="$work/$t"
  mkdir -p "$corpus"  # may already hold generated seeds
  [ -d "fuzz/corpus/$t" ] && cp -R "fuzz/corpus/$t/." "$corpus/"
  dict=()
  [ -f "fuzz/dict/$t.dict" ] && dict=(-dict="fuzz/dict/$t.dict")
  log="$artifacts/$t.log"
  echo "fuzz: $t for ${SECONDS_PER_TARGET}s ($(find "$corpus" -type f | wc -l) seeds)"
  set +e
  fork=()
  [ "$FORK" -gt 0 ] && fork=(-fork="$FORK")
  "$binary" -max_total_time="$SECONDS_PER_TARGET" -max_len="$MAX_LEN" -timeout=25 -rss_limit_mb=2560 \
    -print_final_stats=1 -artifact_prefix="$artifacts/$t-" "${fork[@]}" "${dict[@]}" "$corpus" > "$log" 2>&1
  rc=$?
  set -e
  stats=$(grep -E '^stat::number_of_executed_units|^stat::average_exec_per_sec' "$log" | tr '\n' ' ')
  if [ $rc -ne 0 ]; then
    failed+=("$t")
    echo "fuzz: $t FAILED (exit $rc); log $log"
    grep -E '^==== |^SUMMARY|runtime error|ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)' "$log" | head -8 || true
    grep -E 'Test unit written to' "$log" | sed 's/.*Test unit written to /fuzz: reproducer: /' || true
    echo "fuzz: reproduce with: $binary <reproducer>"
  else
    echo "fuzz: $t ok: $stats"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: FAILED: ${failed[*]}"
  exit 1
fi
echo "fuzz: all ${#targets[@]} targets ok"
