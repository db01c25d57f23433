# Sourced by scripts/test.sh and scripts/sanitizer-build.sh. gbt_pick_generator <build dir>: a new
# build folder uses Ninja when it is installed (scripts/install-deps.sh installs ninja-build): Ninja
# compiles the objects of a target while the libraries it links are still being built, where Make
# waits for each library before it starts on what links it, which leaves one of two cores idle
# behind each of the long CGAL and Eigen translation units. An existing build folder keeps the
# generator it was configured with, and a CMAKE_GENERATOR set by the caller wins.
gbt_pick_generator()
{
    if [ -z "${CMAKE_GENERATOR:-}" ] && [ ! -f "$1/CMakeCache.txt" ] && command -v ninja >/dev/null; then
        export CMAKE_GENERATOR=Ninja
    fi
}
