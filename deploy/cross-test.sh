#!/usr/bin/env bash
# `make cross-test`: runs the unit tests of the aarch64 build under qemu user-mode emulation.
# binfmt_misc is not mounted on the build machines, so nothing runs an arm64 binary by itself:
# the toolchain file sets CMAKE_CROSSCOMPILING_EMULATOR ("qemu-aarch64 -L /"), ctest starts each
# test through it, and a test that starts a program of this build itself (insd, insd-echo,
# insd-nmea, insd-eval) puts INSD_TEST_EXEC_WRAPPER (the same command) in front of it, so the
# end-to-end tests run emulated too. Wall-clock bounds stretch by INSD_TEST_TIME_SCALE.
#
# Left out, each with its reason printed: tests labelled `native-only` (they need the host itself)
# and `spawns` (they start programs of this build outside the wrapper; move them to the wrapper
# or to `native-only`). EXCLUDE=regex leaves out more by name.
# Usage: deploy/cross-test.sh [build-dir]
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/.." && pwd)
build=${1:-$top/build/aarch64}
jobs=${JOBS:-$(nproc)}
excluded_labels='^(native-only|spawns)$'

[ -f "$build/CTestTestfile.cmake" ] || PACKAGE=0 "$here/cross-build.sh" "$build"
"$here/cross-deps.sh"

# Why a test cannot run emulated, by name; a test not named here is explained by its label.
reason() {
  case "$1" in
    test_vm_kernel) echo "boots an amd64 Debian kernel in qemu-system and runs this build's insd inside that VM: an arm64 insd cannot run there" ;;
    soak_*) echo "the soak runner (python) starts bin/insd directly, not behind INSD_TEST_EXEC_WRAPPER" ;;
    test_dds_security_insd) echo "labelled spawns by its owner: it starts bin/insd itself" ;;
    test_ins_drag) echo "ten simulated outage flights, an accuracy comparison (over 900 s emulated); test_ins_uav_flights runs the same code emulated" ;;
    *) echo "labelled $2 (see its CMakeLists.txt)" ;;
  esac
}
echo "not run under emulation:"
for label in native-only spawns; do
  ctest --test-dir "$build" -N -L "^${label}\$" | sed -n 's/^ *Test *#[0-9]*: *//p' | while read -r name; do
    echo "  $name: $(reason "$name" "$label")"
  done
done

start=$(date +%s)
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout "${TIMEOUT:-1200}" -LE "$excluded_labels" \
      ${EXCLUDE:+-E "$EXCLUDE"} || status=$?
echo "emulated tests took $(( $(date +%s) - start )) s"
exit $status
