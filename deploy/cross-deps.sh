#!/usr/bin/env bash
# Installs what the aarch64 cross build and its emulated tests need, only what is missing:
# the cross compiler, qemu user-mode emulation, and the target libraries as Debian multiarch
# :arm64 packages (co-installable with the amd64 ones: all are Multi-Arch: same).
set -euo pipefail

host_pkgs=(crossbuild-essential-arm64 qemu-user cmake pkg-config libeigen3-dev cyclonedds-dev
           libboost-dev nlohmann-json3-dev  # header-only (the web sink): the host's headers serve the arm64 build
           cyclonedds-tools dpkg-dev file)
arm64_pkgs=(libtomlplusplus-dev:arm64 libspdlog-dev:arm64 libfmt-dev:arm64 cyclonedds-dev:arm64
            libgtest-dev:arm64 libgmock-dev:arm64 libbenchmark-dev:arm64 libsystemd-dev:arm64)

SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO=sudo
export DEBIAN_FRONTEND=noninteractive

updated=0
if ! dpkg --print-foreign-architectures | grep -qx arm64; then
  $SUDO dpkg --add-architecture arm64
  $SUDO apt-get update -qq
  updated=1
fi

missing=()
for p in "${host_pkgs[@]}" "${arm64_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "installing: ${missing[*]}"
[ "$updated" -eq 1 ] || $SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
