#!/usr/bin/env bash
# Boots the test VM and runs the real-kernel CAN and I2C cases in it (tests/vm/README.md).
#   1. the cached base (kernel, modules, busybox) from vm_image.sh, built once per clean build;
#   2. an initramfs of that base plus insd, the plugins the cases use, the in-VM test programs,
#      can-utils / i2c-tools / ip, and every shared library they need (ldd), with the loader;
#   3. qemu (TCG, no network, no disk), serial console to a file; init.sh prints one
#      "VMTEST <case> PASS|FAIL" line per case and "VMTEST DONE <n_failed>".
# Exit status 0 only when DONE reports 0 failures. Anything missing (qemu, the kernel package, a
# target) is a failure with its reason, never a silent pass.
# Usage: run_vm.sh --base DIR --work DIR --bin DIR --plugins DIR [--missing "targets"] [--timeout s]
set -uo pipefail
here=$(cd "$(dirname "$0")" && pwd)
base="" work="" bin="" plugins="" missing="" boot_timeout=420
while [ $# -gt 0 ]; do
  case "$1" in
    --base) base=$2; shift 2 ;;
    --work) work=$2; shift 2 ;;
    --bin) bin=$2; shift 2 ;;
    --plugins) plugins=$2; shift 2 ;;
    --missing) missing=$2; shift 2 ;;
    --timeout) boot_timeout=$2; shift 2 ;;
    *) echo "run_vm: unknown argument $1" >&2; exit 2 ;;
  esac
done
fail() { echo "VMTEST FAIL: $*"; exit 1; }
[ -n "$base" ] && [ -n "$work" ] && [ -n "$bin" ] && [ -n "$plugins" ] || fail "usage: run_vm.sh --base DIR --work DIR --bin DIR --plugins DIR"
[ -z "$missing" ] || fail "targets not in this build: $missing (configure without INSD_ONLY, or add their folders)"

"$here/vm_image.sh" "$base" || fail "cannot build the VM base image (see above)"
command -v qemu-system-x86_64 >/dev/null || fail "qemu-system-x86_64 missing (apt-get install qemu-system-x86)"

root=$work/root
rm -rf "$work"
mkdir -p "$root"/{insd/bin,insd/plugins,data,proc,sys,dev,tmp,usr/bin,usr/sbin}
cp -a "$base/root/." "$root/"

elves=()
copy_elf() {  # source, destination inside the root
  cp -L "$1" "$root/$2" || fail "cannot copy $1"
  elves+=("$1")
}
copy_elf "$bin/insd" insd/bin/insd
copy_elf "$bin/vm_kernel_io_test" insd/bin/vm_kernel_io_test
for p in imu_can imu_i2c complementary console; do
  copy_elf "$plugins/libinsd_$p.so" "insd/plugins/libinsd_$p.so"
done
for tool in ip canplayer candump cansend i2cset i2cget i2cdetect; do
  path=$(command -v "$tool") || fail "$tool missing on the host (can-utils, i2c-tools, iproute2)"
  copy_elf "$path" "usr/bin/$tool"
done
# Shared libraries at the paths the loader looks for them (the ASan/UBSan runtimes included).
for e in "${elves[@]}"; do
  ldd "$e" | awk '/=> \// {print $3} /^\t\/[^ ]+ \(/ {print $1}' | while read -r lib; do
    [ -e "$root$lib" ] && continue
    mkdir -p "$root$(dirname "$lib")"
    cp -L "$lib" "$root$lib"
  done
done
[ -e "$root/lib64/ld-linux-x86-64.so.2" ] || fail "the dynamic loader was not found by ldd"

"$bin/vm_make_mbed_log" "$root/data/mbed.log" 10 100 > "$root/data/attitude" || fail "vm_make_mbed_log failed"
cp "$here/vm_can.toml" "$root/data/vm_can.toml"
cp "$here/init.sh" "$root/init"
chmod +x "$root/init"
( cd "$root" && find . | cpio -o -H newc --quiet ) > "$work/initramfs.cpio" || fail "cpio failed"
echo "run_vm: initramfs $(du -h "$work/initramfs.cpio" | cut -f1), booting $(cat "$base/.complete") (TCG)"

start=$(date +%s)
timeout "$boot_timeout" qemu-system-x86_64 -accel tcg -cpu max -m 1024 -smp 1 \
  -kernel "$base/vmlinuz" -initrd "$work/initramfs.cpio" \
  -append "console=ttyS0 panic=-1 quiet loglevel=3 no_timer_check" \
  -display none -monitor none -serial "file:$work/console.log" -nic none -no-reboot < /dev/null
qemu_rc=$?
cat "$work/console.log"
echo "run_vm: qemu exit status $qemu_rc after $(( $(date +%s) - start )) s"
[ $qemu_rc -eq 124 ] && fail "the VM did not power off within ${boot_timeout} s"

echo "---- VM cases"
grep -a '^VMTEST ' "$work/console.log" | tr -d '\r'
done_line=$(grep -a '^VMTEST DONE ' "$work/console.log" | tr -d '\r' | tail -1)
[ -n "$done_line" ] || fail "no 'VMTEST DONE' line: init died or the kernel did not boot"
n_failed=${done_line#VMTEST DONE }
[ "$n_failed" = 0 ] || fail "$n_failed VM case(s) failed"
grep -aq ' PASS' "$work/console.log" || fail "no case ran"
echo "VMTEST ALL PASS"
