#!/usr/bin/env bash
# Builds with warnings as errors and runs the whole test suite, then the unit tests again
# under AddressSanitizer + UndefinedBehaviorSanitizer, and checks the formatting.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
jobs=$(nproc)
# Tests run side by side (ctest -j): threads that spin-wait for a busy core would stall them.
export OMP_WAIT_POLICY=PASSIVE

cmake -S . -B build-ci -DCMAKE_BUILD_TYPE=Release -DGRANULA_WERROR=ON
cmake --build build-ci -j"$jobs"
(cd build-ci && ctest --output-on-failure -j"$jobs" --timeout 900)

cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANULA_WERROR=ON -DGRANULA_SANITIZE=ON \
      -DGRANULA_BENCH=OFF
cmake --build build-asan -j"$jobs" --target granula_tests
# Leak checking is off: the MPI runtime under hypre keeps allocations alive until exit.
# The oscillating drop's reduced run (800 fluid steps on 42^3 cells: its damping needs R = 16)
# would take minutes under the sanitizers; the static drop and the other fluid tests run the
# same solver there. GRANULA_ASAN_FILTER, where set, replaces this filter (exclusion included).
ASAN_OPTIONS=detect_leaks=0:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
  ./build-asan/granula_tests --gtest_brief=1 \
  --gtest_filter="${GRANULA_ASAN_FILTER:-*:-FluidOscillatingDrop.ReducedFrequencyAndDampingMatchLamb}"

files=$(git ls-files 'src/*.cpp' 'src/*.hpp' 'tests/*.cpp' 'bench/*.cpp')
if ! clang-format --dry-run --Werror $files; then
  echo "formatting differs from .clang-format: run clang-format -i on the files above"; exit 1
fi
echo "all tests passed"
