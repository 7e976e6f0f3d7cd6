#!/usr/bin/env bash
# Installs what is missing (Debian 12), builds Deform, and runs the whole test suite:
# the release build with every test layer, the ASan+UBSan build of the C++ tests, then the
# portable build (Clang, portable code only, no TetGen, no CGAL) of the C++ tests.
set -euo pipefail
cd "$(dirname "$0")/.."

bash Utilities/setup-debian.sh

jobs=$(nproc)
cmake --preset default
cmake --build --preset default -j "$jobs"
ctest --preset default -j "$jobs"

cmake --preset asan
cmake --build --preset asan -j "$jobs"
ctest --preset asan -j "$jobs"

cmake --preset portable
cmake --build --preset portable -j "$jobs"
ctest --preset portable -j "$jobs"
