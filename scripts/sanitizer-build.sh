# Sourced by scripts/sanitize.sh and scripts/fuzz.sh: configures and builds gbt with clang-14,
# AddressSanitizer and UndefinedBehaviorSanitizer (Debug, -O1, every finding fatal; line tables
# only: enough for symbolized reports, a fifth faster to compile than full -g) and, in the code the
# fuzz targets run, libFuzzer coverage instrumentation (CMakeLists.txt), in one build directory
# that both scripts share, so that CI compiles the instrumented library once (the Python module is
# off: an instrumented extension would need the sanitizer runtime preloaded into the interpreter).
# Usage: gbt_sanitizer_build <target>...
gbt_sanitizer_dir="${GBT_SANITIZER_BUILD_DIR:-build-asan}"
. "$(dirname "${BASH_SOURCE[0]}")/generator.sh"

gbt_sanitizer_build()
{
    gbt_pick_generator "$gbt_sanitizer_dir"
    local flags="-O1 -gline-tables-only -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=all"
    cmake -S . -B "$gbt_sanitizer_dir" -DCMAKE_BUILD_TYPE=Debug \
        -DCMAKE_CXX_COMPILER=clang++-14 \
        -DCMAKE_CXX_FLAGS_DEBUG="$flags" \
        -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" \
        -DGBT_BUILD_TESTS=ON -DGBT_BUILD_FUZZERS=ON -DGBT_BUILD_BENCHMARKS=OFF -DGBT_BUILD_EXAMPLES=OFF -DGBT_BUILD_PYTHON=OFF >/dev/null
    cmake --build "$gbt_sanitizer_dir" -j"${GBT_JOBS:-2}" --target "$@"
}

# Leaks are findings too (except third-party ones listed in fuzz/lsan.supp); UBSan prints where and stops.
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:halt_on_error=1:detect_stack_use_after_return=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan.supp}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
