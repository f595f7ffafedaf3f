#!/usr/bin/env bash
# Installs the Debian packages insd needs to build, test and run, only those that are missing.
# Usage: deploy/install-deps.sh [run|test]   (run: what `make run` needs; test: everything)
set -euo pipefail
want=${1:-test}

run_pkgs=(build-essential cmake pkg-config libeigen3-dev libtomlplusplus-dev libspdlog-dev
          libfmt-dev cyclonedds-dev cyclonedds-tools libgtest-dev libgmock-dev libbenchmark-dev libboost-dev libsystemd-dev
          nlohmann-json3-dev)  # the web sink: Boost.Beast (libboost-dev, header-only) + nlohmann-json (header-only)
# Every test case runs (under CI a skip fails it, tests/support/skip_allowlist.txt): clang and
# libclang-rt-dev for the libFuzzer targets (configure fails under CI without them), openssl and
# Cyclone's security plugins (libddsc0debian ships them) for the DDS Security suite's test PKI.
test_pkgs=(clang libclang-rt-dev gnuplot-nox can-utils libddsc0debian
           qemu-system-x86 busybox-static i2c-tools cpio openssl python3
           chromium)  # tests/web: Foxglove's npm client (node, npm below) and the dashboard in headless Chromium
# The px4_dds sink's independent subscriber (tests/px4): Fast DDS, what PX4's uXRCE-DDS agent is
# built on, with fastddsgen generating its types from interfaces/dds/px4_msgs.idl.
test_pkgs+=(libfastrtps-dev fastddsgen)
# node and npm: Debian's, unless a Node.js is already there (NodeSource's nodejs bundles npm and
# conflicts with Debian's npm package, so the command is what counts, not the package).
if [ "$want" = test ] && ! command -v node >/dev/null; then test_pkgs+=(nodejs); fi
if [ "$want" = test ] && ! command -v npm >/dev/null; then test_pkgs+=(npm); fi

pkgs=("${run_pkgs[@]}")
[ "$want" = test ] && pkgs+=("${test_pkgs[@]}")

missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "installing: ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
