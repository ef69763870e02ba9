#!/usr/bin/env bash
# Build the C++ core and its tests with AddressSanitizer and UndefinedBehaviorSanitizer and run
# them with ctest. Usage: cpp/tests/run-sanitizers.sh [build-dir]   (needs cmake, a C++17
# compiler with the sanitizers, and Eigen: the PyPI package cmeel-eigen in the active Python,
# or a system Eigen).
set -euo pipefail
here="$(cd "$(dirname "$0")/../.." && pwd)"
build="${1:-$here/build-sanitize}"
cmake -S "$here" -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DOTMESH_SANITIZE=ON -DOTMESH_BUILD_TESTS=ON \
  -DOTMESH_BUILD_PYTHON=OFF -DPython_EXECUTABLE="$(command -v python3 || command -v python)"
cmake --build "$build" -j2 --target otmesh-core-tests
# leaks are reported too; OpenMP's thread pool is alive at exit, so its allocations are not leaks
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1"
ctest --test-dir "$build" --output-on-failure
