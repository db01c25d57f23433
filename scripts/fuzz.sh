#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/; clang-14, ASan + UBSan, build dir build-asan shared with
# scripts/sanitize.sh) and runs each for GBT_FUZZ_SECONDS (default 60), GBT_JOBS (default 2) at a
# time, from seed corpora made of examples/ and meshes/ (plus fuzz/seeds). A finding (crash, hang
# over 10 s, leak, or a wrong answer as fuzz/FuzzEntry.h defines it) stops that target, leaves the
# input under build-asan/fuzz/artifacts/<target>/ and fails the script; fix it, then keep the input under
# fuzz/regressions/<target>/ (the FuzzRegressions ctest test replays them).
# Usage: scripts/fuzz.sh [target...]   (targets: scene plan mesh problem; default all)
set -euo pipefail
cd "$(dirname "$0")/.."
. scripts/sanitizer-build.sh
seconds="${GBT_FUZZ_SECONDS:-60}"
# A fixed libFuzzer seed (GBT_FUZZ_SEED) and a fresh corpus make a run repeatable: a longer run
# explores the same inputs first, so a finding in CI can be replayed locally.
fuzz_seed="${GBT_FUZZ_SEED:-1}"
targets=("$@")
[ ${#targets[@]} -gt 0 ] || targets=(scene plan mesh problem)
gbt_sanitizer_build "${targets[@]/#/fuzz_}"
work="$gbt_sanitizer_dir/fuzz"

# Seeds: scene YAML from examples/ and fuzz/seeds/scene (extreme numbers); plan JSON from
# fuzz/seeds/plan; mesh inputs are a format byte (the index of the extension in fuzz/FuzzEntry.cpp's
# list) followed by the file; problem inputs (edits of a scene, fuzz/FuzzProblem.cpp) from
# fuzz/seeds/problem and fuzz/regressions/problem. fuzz/<target>.dict (if any) is the target's
# libFuzzer dictionary (extreme numbers: 1e308, 1e-300, 1e10, inf, NaN).
seed()
{
    local target=$1 dir="$work/seeds/$1"
    rm -rf "$dir" && mkdir -p "$dir"
    case $target in
    scene) cp examples/scenes/*.yaml examples/bench/*.yaml fuzz/seeds/scene/*.yaml "$dir"/ ;;
    plan) cp fuzz/seeds/plan/* "$dir"/ ;;
    problem) cp fuzz/seeds/problem/* fuzz/regressions/problem/* "$dir"/ ;;
    mesh)
        local exts=(obj stl ply dae gltf glb) f e i
        for f in meshes/* fuzz/seeds/mesh/*; do
            e="${f##*.}"
            for i in "${!exts[@]}"; do
                [ "${exts[$i]}" = "$e" ] || continue
                { printf "\\x$(printf %02x "$i")"; cat "$f"; } >"$dir/$(basename "$f")"
            done
        done
        ;;
    esac
}

# One target: a fresh corpus, its exit status in $work/<target>.rc.
fuzz_one()
{
    local t=$1 rc=0 dict=()
    [ -f "fuzz/$t.dict" ] && dict=(-dict="fuzz/$t.dict")
    seed "$t"
    rm -rf "$work/corpus/$t"
    mkdir -p "$work/corpus/$t" "$work/artifacts/$t"
    "$gbt_sanitizer_dir/fuzz/fuzz_$t" -max_total_time="$seconds" -seed="$fuzz_seed" -timeout=10 -rss_limit_mb=2048 \
        "${dict[@]}" -print_final_stats=1 -artifact_prefix="$work/artifacts/$t/" \
        "$work/corpus/$t" "$work/seeds/$t" >"$work/$t.log" 2>&1 || rc=$?
    echo "$rc" >"$work/$t.rc"
}

# Each libFuzzer process uses one core.
jobs="${GBT_JOBS:-2}"
running=0
for t in "${targets[@]}"; do
    echo "fuzz: $t for $seconds s" >&2
    rm -f "$work/$t.rc"
    fuzz_one "$t" &
    running=$((running + 1))
    if [ "$running" -ge "$jobs" ]; then
        wait -n
        running=$((running - 1))
    fi
done
wait

status=0
summary=()
for t in "${targets[@]}"; do
    log="$work/$t.log"
    rc=$(cat "$work/$t.rc")
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    line="$t: ${execs:-?} executions in ${seconds} s, exit $rc"
    if [ "$rc" -ne 0 ]; then
        status=1
        line="$line (finding: $(ls "$work/artifacts/$t" | head -3 | tr '\n' ' '))"
        grep -m3 -E "gbt fuzz finding|ERROR: |runtime error" "$log" >&2 || true
    fi
    summary+=("$line")
done
printf 'fuzz: %s\n' "${summary[@]}" >&2
exit $status
