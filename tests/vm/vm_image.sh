#!/usr/bin/env bash
# Builds the cached part of the VM test image under $1 (normally <build>/vm/base), from Debian
# packages only: the kernel package's vmlinuz and the CAN/I2C modules the cases need (with their
# dependencies, decompressed), and busybox-static. Done once per
# clean build: a stamp file records the kernel it was made from.
# Usage: tests/vm/vm_image.sh BASE_DIR
set -euo pipefail
base=${1:?usage: vm_image.sh BASE_DIR}
stamp=$base/.complete

# The modules the cases load, in load order; their dependencies are added from modules.dep.
modules=(can can-raw can-dev vcan i2c-dev i2c-stub)
host_pkgs=(qemu-system-x86 busybox-static can-utils i2c-tools cpio)

die() { echo "vm_image: $*" >&2; exit 1; }

[ -f "$stamp" ] && exit 0

# Host tools, installed like deploy/install-deps.sh does when missing (no prompt).
missing=()
for p in "${host_pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "vm_image: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO=sudo
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq || true
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" \
    || die "cannot install ${missing[*]} (needed to boot the test VM)"
fi

# The kernel Debian's linux-image-amd64 currently points at (a signed 6.x image).
kpkg=$(apt-cache depends linux-image-amd64 2>/dev/null | awk '/Depends: linux-image-[0-9]/ {print $2; exit}')
[ -n "$kpkg" ] || kpkg=$(apt-cache search --names-only '^linux-image-6\.1\.0-[0-9]+-amd64$' | awk '{print $1}' | sort -V | tail -1)
[ -n "$kpkg" ] || die "no Debian kernel package found (apt-cache depends linux-image-amd64)"

rm -rf "$base/root" "$base/kernel"
mkdir -p "$base/download" "$base/kernel"
# A download interrupted or left by a failed run is reused only when dpkg can read it.
ls "$base/download/${kpkg}"_*.deb >/dev/null 2>&1 && dpkg-deb -I "$base/download/${kpkg}"_*.deb >/dev/null 2>&1 \
  || ( cd "$base/download" && rm -f ./*.deb && apt-get download -qq "$kpkg" 2>&1 | grep -v '^W: Download is performed unsandboxed' ) \
  || true
ls "$base/download/${kpkg}"_*.deb >/dev/null 2>&1 || die "apt-get download $kpkg failed"
dpkg -x "$base/download/${kpkg}"_*.deb "$base/kernel" || die "dpkg -x of $kpkg failed"
kver=${kpkg#linux-image-}
vmlinuz=$base/kernel/boot/vmlinuz-$kver
moddir=$base/kernel/lib/modules/$kver
[ -f "$vmlinuz" ] || die "$vmlinuz missing in $kpkg"
# The package ships no modules.dep (its postinst runs depmod): each module's own .modinfo
# "depends=" field gives its dependencies; modules built into the kernel need no file.
modfile() {  # name -> path of its .ko[.xz|.zst] in the package ("" if built in)
  local pat=${1//[-_]/[-_]}
  grep -qE "/${pat}\.ko$" "$moddir/modules.builtin" && return 0
  find "$moddir/kernel" -regextype posix-extended -regex ".*/${pat}\.ko(\.xz|\.zst|\.gz)?" | head -1
}
unpack() {  # module file -> uncompressed stream on stdout
  case "$1" in
    *.xz) xz -dc "$1" ;; *.zst) zstd -qdc "$1" ;; *.gz) gzip -dc "$1" ;; *) cat "$1" ;;
  esac
}
mkdir -p "$base/root/modules"
: > "$base/root/modules/load-order"
declare -A seen=()
add_module() {
  local name=$1 src out deps d
  [ -n "${seen[$name]:-}" ] && return 0
  seen[$name]=1
  src=$(modfile "$name")
  if [ -z "$src" ]; then
    grep -qE "/${name//[-_]/[-_]}\.ko$" "$moddir/modules.builtin" && return 0
    die "module $name not in $kpkg"
  fi
  out=$base/root/modules/$(basename "${src%%.ko*}").ko
  unpack "$src" > "$out"
  deps=$(objcopy -O binary --only-section=.modinfo "$out" /dev/stdout | tr '\0' '\n' | sed -n 's/^depends=//p')
  for d in ${deps//,/ }; do add_module "$d"; done
  basename "$out" >> "$base/root/modules/load-order"   # after its dependencies
}
for m in "${modules[@]}"; do add_module "$m"; done

cp "$vmlinuz" "$base/vmlinuz"
[ -x /bin/busybox ] || die "busybox-static not installed"
ldd /bin/busybox >/dev/null 2>&1 && die "/bin/busybox is not the static build (install busybox-static)"
mkdir -p "$base/root/bin"
cp /bin/busybox "$base/root/bin/busybox"
rm -rf "$base/download" "$base/kernel"
echo "$kpkg" > "$stamp"
echo "vm_image: $kpkg with $(wc -l < "$base/root/modules/load-order") modules in $base"
