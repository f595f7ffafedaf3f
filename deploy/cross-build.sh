#!/usr/bin/env bash
# `make cross`: builds every binary and plugin of insd for aarch64 (Raspberry Pi OS 64-bit /
# Debian arm64) into build/aarch64, and the arm64 .deb beside them.
# Usage: deploy/cross-build.sh [build-dir]   (JOBS=n to set the parallelism)
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
build=${1:-$top/build/aarch64}
jobs=${JOBS:-$(nproc)}

"$here/cross-deps.sh"
start=$(date +%s)
cmake -S "$top" -B "$build" -DCMAKE_TOOLCHAIN_FILE="$here/aarch64-linux-gnu.cmake" \
      -DCMAKE_BUILD_TYPE=${BUILD_TYPE:-RelWithDebInfo} -DINSD_WERROR=${INSD_WERROR:-OFF} ${CMAKE_ARGS:-}
cmake --build "$build" -j "$jobs"
if [ "${PACKAGE:-1}" = 1 ]; then
  (cd "$build" && cpack -G DEB)
fi
echo "cross build took $(( $(date +%s) - start )) s: $build"
file "$build/bin/insd" 2>/dev/null || true
