#!/usr/bin/env bash
# Builds conetrace with clang under AddressSanitizer + UndefinedBehaviorSanitizer (and libFuzzer coverage) into
# build/sanitize, runs the whole test suite there, then runs each libFuzzer target for CONETRACE_FUZZ_SECONDS
# (default 60) from its committed seed corpus (tests/fuzz/corpus/<target>, the regression inputs included).
# Any sanitizer report, crash, leak, timeout or failing test fails the script. Called by scripts/test.sh.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${CONETRACE_FUZZ_SECONDS:-60}
jobs=$(nproc)

# intercept_tls_get_addr=0: clang 14's runtime can mistake a dynamic TLS block (the dlopen'ed texture plugin's
# threads) for a glibc 2.19 one by its address alone and then crash LeakSanitizer's tracer at exit, after a
# passing test ("Tracer caught signal 11"); the interceptor only serves that mistaken case on glibc >= 2.25
# (google/sanitizers#1322). The sanitize test preset (CMakePresets.json) sets the same options for ctest.
export ASAN_OPTIONS=halt_on_error=1:detect_leaks=1:intercept_tls_get_addr=0
export UBSAN_OPTIONS=halt_on_error=1:print_stacktrace=1

start=$SECONDS
cmake --preset sanitize >/dev/null
cmake --build --preset sanitize -j "$jobs"
built=$SECONDS
ctest --preset sanitize -j "$jobs"
tested=$SECONDS

# Fuzzing only: leaks inside assimp are suppressed (tests/fuzz/lsan.supp says which and why).
fuzz_lsan="suppressions=$PWD/tests/fuzz/lsan.supp"
fuzz_out=build/sanitize/fuzz
mkdir -p "$fuzz_out/artifacts"
for target in scene_json_fuzz mesh_import_fuzz pipeline_fuzz; do
  corpus=tests/fuzz/corpus/${target%_fuzz}
  work=$fuzz_out/corpus/${target%_fuzz}  # new inputs go here; the committed corpus is only read
  mkdir -p "$work"
  dict=tests/fuzz/${target%_fuzz}.dict
  [[ $target == pipeline_fuzz ]] && dict=tests/fuzz/scene_json.dict  # the pipeline's input is a scene too
  echo "test-sanitize: $target for ${seconds} s" >&2
  LSAN_OPTIONS=$fuzz_lsan "build/sanitize/tests/fuzz/$target" "$work" "$corpus" -dict="$dict" -max_total_time="$seconds" -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 -artifact_prefix="$fuzz_out/artifacts/$target-" \
    2>"$fuzz_out/$target.log" || { tail -n 60 "$fuzz_out/$target.log" >&2; echo "test-sanitize: $target found a bug" >&2; exit 1; }
  grep -E '^stat::number_of_executed_units' "$fuzz_out/$target.log" | sed "s/^/test-sanitize: $target /" >&2
done
echo "test-sanitize: build $((built - start)) s, sanitized suite $((tested - built)) s, fuzzing $((SECONDS - tested)) s" >&2
