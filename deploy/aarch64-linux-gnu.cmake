# Cross toolchain for aarch64 Debian / Raspberry Pi OS (64-bit), on a Debian amd64 host with
#   crossbuild-essential-arm64 and the dependencies as multiarch :arm64 packages
#   (deploy/cross-deps.sh installs them). Usage:
#   cmake -S . -B build/aarch64 -DCMAKE_TOOLCHAIN_FILE=deploy/aarch64-linux-gnu.cmake
#
# Multiarch, not a sysroot: the :arm64 -dev packages put their libraries and CMake package files
# in /usr/lib/aarch64-linux-gnu, which CMake searches once CMAKE_LIBRARY_ARCHITECTURE names it,
# and the headers in /usr/include are the same for both architectures (Multi-Arch: same).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_STRIP aarch64-linux-gnu-strip)  # CPack strips the package's binaries with the target's

# Search only the target's library folders for libraries and packages, only the host for programs
# (idlc, the Cyclone IDL compiler, runs at build time: it must be the host's /usr/bin/idlc).
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_IGNORE_PREFIX_PATH /usr/lib/x86_64-linux-gnu)
set(CMAKE_IGNORE_PATH /usr/lib/x86_64-linux-gnu/cmake)

# pkg-config (libsystemd): only the arm64 .pc files.
set(ENV{PKG_CONFIG_LIBDIR} "/usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig")
set(ENV{PKG_CONFIG_PATH} "")

# The IDL compiler: Cyclone's idlc_generate() looks for the `idlc` program outside the find root
# when CMAKE_CROSSCOMPILING, so it runs the host's /usr/bin/idlc (cyclonedds-tools, same version
# as the arm64 library), never the arm64 binary.

# ctest runs every test through user-mode emulation (binfmt_misc is not mounted here, so the
# emulator is named explicitly). The prefix is `/`, not /usr/aarch64-linux-gnu: the programs find
# their libraries (libc.so.6 included) through ld.so.cache in the multiarch libc6:arm64 folders, so
# the loader must be that package's /lib/ld-linux-aarch64.so.1 too. The cross package's loader is
# another glibc build (libc6-arm64-cross lags libc6:arm64), and with a loader and a libc of two
# builds every thread start and every fork() spins forever under qemu.
find_program(INSD_QEMU_AARCH64 NAMES qemu-aarch64 qemu-aarch64-static)
if(INSD_QEMU_AARCH64)
  set(CMAKE_CROSSCOMPILING_EMULATOR ${INSD_QEMU_AARCH64} -L /)
endif()
# qemu's TCG runs arm64 code several times slower than the host runs its own: the factor by which
# tests stretch their wall-clock bounds (INSD_TEST_TIME_SCALE in their environment).
set(INSD_TEST_TIME_SCALE 10 CACHE STRING "slow-down of the emulated tests against native runs")

# Packages built from this tree are for arm64.
set(CPACK_DEBIAN_PACKAGE_ARCHITECTURE arm64)
