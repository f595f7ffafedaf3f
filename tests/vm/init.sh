#!/bin/busybox sh
# /init of the test VM (tests/vm/README.md). Loads the CAN and I2C modules, creates vcan0 and the
# i2c-stub bus, runs every GoogleTest case of vm_kernel_io_test and the insd service case, one
# "VMTEST <case> PASS|FAIL" line each on the serial console, then "VMTEST DONE <n_failed>", and
# powers off. Anything unexpected still ends in a DONE line (or, if init dies, in no DONE line,
# which the host counts as a failure).
/bin/busybox --install -s /bin
export PATH=/usr/sbin:/usr/bin:/sbin:/bin
mount -t proc proc /proc
mount -t sysfs sysfs /sys
mount -t devtmpfs devtmpfs /dev
mount -t tmpfs tmpfs /tmp
# LeakSanitizer needs ptrace-like features the minimal VM lacks; leaks are checked on the host.
export ASAN_OPTIONS=detect_leaks=0:abort_on_error=0
export UBSAN_OPTIONS=print_stacktrace=1
failed=0
verdict() {  # case, exit status
  if [ "$2" -eq 0 ]; then echo "VMTEST $1 PASS"; else echo "VMTEST $1 FAIL"; failed=$((failed + 1)); fi
}

ok=0
for m in $(cat /modules/load-order); do
  args=""
  [ "$m" = i2c-stub.ko ] && args="chip_addr=0x68,0x0c,0x76,0x77,0x75"   # MPU-9250, AK8963, BMP280, BMP388, MS5611
  insmod /modules/$m $args || { echo "insmod $m failed"; ok=1; }
done
ip link add dev vcan0 type vcan && ip link set vcan0 up || ok=1
[ -e /dev/i2c-0 ] || { echo "no /dev/i2c-0"; ok=1; }
verdict setup_modules_vcan_i2c_stub $ok

if [ $ok -eq 0 ]; then
  # Each GoogleTest case on its own, so a crash in one does not hide the others.
  cases=$(/insd/bin/vm_kernel_io_test --gtest_list_tests | awk '/^[^ ]/ {s=$1} /^  / {print s $1}')
  [ -n "$cases" ] || verdict gtest_list 1
  for c in $cases; do
    /insd/bin/vm_kernel_io_test --gtest_filter="$c" --gtest_brief=1
    verdict "$c" $?
  done

  # The service: insd on vcan0 fed by canplayer from the recorded log, complementary filter,
  # console sink. It must exit 0 and the last status line must show the log's attitude.
  ip link set vcan0 up
  canplayer -I /data/mbed.log vcan0=can0 &
  player=$!
  /insd/bin/insd --config /data/vm_can.toml --duration 5 > /tmp/insd.out 2>&1
  rc=$?
  kill $player 2>/dev/null; wait $player 2>/dev/null
  cat /tmp/insd.out
  echo "insd exit status $rc"
  ok=$rc
  if [ $rc -eq 0 ]; then
    # attitude_deg ROLL PITCH YAW, as make_mbed_log encoded it; tolerances: 2 deg tilt, 5 deg heading.
    set -- $(cat /data/attitude)
    last=$(grep 'rpy_deg=' /tmp/insd.out | tail -1)
    echo "last status: $last"
    echo "$last" | awk -v r="$2" -v p="$3" -v y="$4" '
      function d(a, b) { x = a - b; while (x > 180) x -= 360; while (x < -180) x += 360; return x < 0 ? -x : x }
      { for (i = 1; i <= NF; ++i) if ($i ~ /^rpy_deg=/) { split(substr($i, 9), v, ","); found = 1 } }
      END { if (!found) { print "no rpy_deg in the status"; exit 1 }
            printf "attitude %s,%s,%s deg, expected %s,%s,%s\n", v[1], v[2], v[3], r, p, y
            exit !(d(v[1], r) < 2 && d(v[2], p) < 2 && d(v[3], y) < 5) }' || ok=1
  fi
  verdict insd_service_on_vcan $ok
fi

echo "VMTEST DONE $failed"
sync
poweroff -f
