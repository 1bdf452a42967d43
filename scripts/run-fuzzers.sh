#!/usr/bin/env bash
# Builds the libFuzzer targets for the three input readers (scene JSON, OBJ/MTL, G-buffer EXR)
# in build-fuzz/ (clang, -DPHONGCL_BUILD_FUZZERS=ON) and runs each for SECONDS on a fresh copy
# of its seed corpus. Exits 1 when any target finds a crash, a sanitizer report, an uncaught
# exception other than an input error, a timeout (10 s for one input) or more than 2 GiB of
# memory, printing the reproducer's path; rerun one with `build-fuzz/fuzz/fuzz_obj FILE`.
#   scripts/run-fuzzers.sh 60          every target for 60 s (CI)
#   scripts/run-fuzzers.sh 20 obj      only fuzz_obj (scene, obj, gbuffer)
set -euo pipefail
cd "$(dirname "$0")/.."

seconds=${1:?usage: scripts/run-fuzzers.sh SECONDS [scene|obj|gbuffer ...]}
shift
targets=("$@")
if ((${#targets[@]} == 0)); then targets=(scene obj gbuffer); fi

cxx=${PHONGCL_FUZZ_CXX:-clang++}
command -v "$cxx" >/dev/null || { echo "run-fuzzers: $cxx not found (install clang)" >&2; exit 2; }

build=build-fuzz
nice cmake -S . -B "$build" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_BUILD_TYPE=RelWithDebInfo \
    -DPHONGCL_BUILD_FUZZERS=ON -DPHONGCL_BUILD_TESTS=OFF -DPHONGCL_BUILD_BENCH=OFF >/dev/null
nice cmake --build "$build" -j2 --target "${targets[@]/#/fuzz_}"

# The seeds of each target: the repository's own inputs and the files kept in fuzz/corpus/.
seeds_of() {
    case "$1" in
        scene) echo scenes/*.json scenes/lecture/*.json fuzz/corpus/scene/* ;;
        obj) echo fuzz/corpus/obj/* ;;
        gbuffer) echo fuzz/corpus/gbuffer/* ;;
        *) echo "run-fuzzers: unknown target $1 (scene, obj, gbuffer)" >&2; exit 2 ;;
    esac
}

# An undefined-behaviour report aborts with its stack, so libFuzzer counts it and keeps the input.
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
for t in "${targets[@]}"; do
    work="$build/run/$t"
    findings="$build/findings/$t"
    rm -rf "$work"
    mkdir -p "$work/corpus" "$findings"
    # shellcheck disable=SC2046  # the globs are meant to split
    cp $(seeds_of "$t") "$work/corpus/" 2>/dev/null || true
    echo "run-fuzzers: fuzz_$t for ${seconds} s on $(ls "$work/corpus" | wc -l) seeds"
    start=$SECONDS
    if nice "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -rss_limit_mb=2048 -timeout=10 \
            -print_final_stats=1 -artifact_prefix="$findings/" "$work/corpus" >"$work/log" 2>&1; then
        echo "run-fuzzers: fuzz_$t: no finding in $((SECONDS - start)) s," \
             "$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$work/log" | grep -o '[0-9]*$') runs," \
             "$(ls "$work/corpus" | wc -l) inputs in its corpus"
    else
        status=1
        echo "run-fuzzers: fuzz_$t: FINDING after $((SECONDS - start)) s; its log: $work/log" >&2
        grep -E '^==[0-9]+==ERROR|runtime error|uncaught exception|SUMMARY|ALARM|out-of-memory|Test unit written' \
            "$work/log" | head -20 >&2 || true
        for unit in $(grep -o 'Test unit written to .*' "$work/log" | sed 's/^Test unit written to //'); do
            echo "run-fuzzers: reproducer: $unit (rerun: $build/fuzz/fuzz_$t $unit)" >&2
        done
    fi
done
exit "$status"
