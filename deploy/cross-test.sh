#!/usr/bin/env bash
# `make cross-test`: runs the unit tests of the aarch64 build under qemu user-mode emulation.
# binfmt_misc is not mounted on the build machines, so nothing runs an arm64 binary by itself:
# the toolchain file sets CMAKE_CROSSCOMPILING_EMULATOR, and ctest starts each test through
# qemu-aarch64. Tests that themselves start another arm64 program (the end-to-end tests that run
# bin/insd) cannot work that way, and are excluded by the label `spawns` or by name (EXCLUDE=regex).
# Usage: deploy/cross-test.sh [build-dir]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
build=${1:-$top/build/aarch64}
jobs=${JOBS:-$(nproc)}

[ -f "$build/CTestTestfile.cmake" ] || PACKAGE=0 "$here/cross-build.sh" "$build"
"$here/cross-deps.sh"
start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout ${TIMEOUT:-1200} -LE spawns \
      ${EXCLUDE:+-E "$EXCLUDE"} || status=$?
echo "emulated tests took $(( $(date +%s) - start )) s"
exit $status
