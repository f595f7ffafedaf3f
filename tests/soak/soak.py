#!/usr/bin/env python3
"""Lockstep soak: SIM_HOURS simulated hours (default 24) of sim -> ekf + complementary -> recorder
+ dds, as fast as the machine allows, with insd's resident memory sampled from outside.

Passes when: insd exits 0 (under AddressSanitizer that includes LeakSanitizer's verdict at exit),
the whole span was processed (estimator cycles = simulated seconds x rate), no deadline miss (the
cycle follows the data's clock), every ring balances (records in = consumed + dropped), every
cumulative counter only grows, failovers are the expected number, and VmRSS after warm-up stays
within the stated bound (under AddressSanitizer: over the run's second half, once the allocator's
quarantine and caches have filled). Prints one table and writes the figures as JSON (--json).

The recorder writes diagnostics0/ for real (the figures come from it) and formats every nav0/ row,
but nav0/data.csv is a symlink to /dev/null: 24 h at 100 Hz would be ~3 GB of CSV for nothing.
The temporary folder is deleted afterwards (--keep keeps it).
"""
from __future__ import annotations

import argparse
import os
import pathlib
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import soaklib  # noqa: E402

# The last second of the process's life (its exit) is left out of the memory verdict.
EXIT_S = 1.0


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.environ.get("BUILD", str(soaklib.SOURCE_DIR / "build" / "release")),
                   help="build folder with bin/insd and lib/insd/plugins (default build/release)")
    p.add_argument("--sim-hours", type=float, default=float(os.environ.get("SIM_HOURS", "24")),
                   help="simulated span (h)")
    p.add_argument("--imu-rate-hz", type=float, default=100.0)
    p.add_argument("--mag-rate-hz", type=float, default=100.0)
    p.add_argument("--gps-rate-hz", type=float, default=5.0)
    p.add_argument("--rate-hz", type=float, default=100.0, help="estimator cycle rate")
    p.add_argument("--estimator-cpu", type=int, default=-1,
                   help="pin the estimator thread (its SCHED_FIFO would otherwise land on any core)")
    p.add_argument("--sample-s", type=float, default=5.0, help="VmRSS sampling period (wall s)")
    p.add_argument("--warmup-fraction", type=float, default=0.1,
                   help="share of the run's wall time before memory is judged")
    p.add_argument("--warmup-min-s", type=float, default=2.0,
                   help="... but at least this (wall s, capped at 60 %% of the run): start-up on a loaded machine takes its time")
    p.add_argument("--bound-kb", type=int, default=2048, help="allowed VmRSS growth after warm-up (kB) ...")
    p.add_argument("--bound-fraction", type=float, default=0.05, help="... or this share of it, if larger")
    p.add_argument("--expect-failovers", type=int, default=0)
    p.add_argument("--sanitizer", choices=("none", "address"), default="none",
                   help="address: the build is ASan's; LeakSanitizer checks at exit")
    p.add_argument("--json", help="write the figures here")
    p.add_argument("--keep", action="store_true", help="keep the temporary folder")
    return p.parse_args()


def run(args: argparse.Namespace) -> dict:
    build = soaklib.find_build(args.build)
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="insd-soak-"))
    record_dir = tmp / "record"
    (record_dir / "nav0").mkdir(parents=True)
    (record_dir / "nav0" / "data.csv").symlink_to(os.devnull)
    duration_s = args.sim_hours * 3600.0
    cfg = soaklib.PipelineConfig(
        lockstep=True, duration_s=duration_s, imu_rate_hz=args.imu_rate_hz, mag_rate_hz=args.mag_rate_hz,
        gps_rate_hz=args.gps_rate_hz, rate_hz=args.rate_hz, record_dir=record_dir, raw=False,
        domain=soaklib.domain_for_run(), estimator_cpu=args.estimator_cpu,
        # mlockall under ASan would try to pin its shadow mappings.
        lock_memory=args.sanitizer == "none")
    config_path = tmp / "soak.toml"
    config_path.write_text(soaklib.config_toml(cfg), encoding="utf-8")
    extra = {}
    if args.sanitizer == "address":
        # A small quarantine keeps ASan's own RSS growth out of the memory verdict; leaks make insd
        # exit with LeakSanitizer's status. 1 MB: with 8 MB the 12 s short soak's second half grew
        # 0.4-15.6 MB (bound 4.5) as the quarantine filled, failing 3 of 12 runs on a 2-core machine
        # with no change to the code it runs; with 1 MB, -0.04 to 3.3 MB over 12 runs.
        extra["ASAN_OPTIONS"] = ":".join(filter(None, [os.environ.get("ASAN_OPTIONS", ""),
                                                       "detect_leaks=1", "quarantine_size_mb=1",
                                                       "exitcode=23"]))
    log_path = tmp / "insd.log"
    uptime_before = soaklib.uptime_line()
    t0 = time.monotonic()
    with open(log_path, "w", encoding="utf-8") as log:
        proc = subprocess.Popen([str(build.insd), "--config", str(config_path)], stdout=log, stderr=subprocess.STDOUT,
                                env=soaklib.insd_env(build, extra))
        sampler = soaklib.MemorySampler(proc.pid, args.sample_s)
        cpu = None
        while proc.poll() is None:
            cpu = soaklib.read_cpu_time_s(proc.pid) or cpu  # the last reading before it exits
            time.sleep(min(1.0, args.sample_s))
        sampler.stop()
    wall_s = time.monotonic() - t0
    log_text = log_path.read_text(encoding="utf-8", errors="replace")
    result: dict = {
        "kind": "soak-lockstep",
        "build": str(pathlib.Path(args.build).resolve()),
        "sanitizer": args.sanitizer,
        "pipeline": "sim -> ekf (primary) + complementary (fallback) -> recorder (raw = false, nav0 to /dev/null) + dds",
        "sim_hours": args.sim_hours,
        "rates_hz": {"imu": args.imu_rate_hz, "mag": args.mag_rate_hz, "gps": args.gps_rate_hz,
                     "estimator": args.rate_hz},
        "uptime_before": uptime_before,
        "uptime_after": soaklib.uptime_line(),
        "wall_s": round(wall_s, 1),
        "speed_x_realtime": round(duration_s / wall_s, 1) if wall_s > 0 else None,
        "insd_cpu_s": {"user": cpu[0], "system": cpu[1]} if cpu else None,
        "exit_status": proc.returncode,
        "leaks_reported": "LeakSanitizer" in log_text,
    }
    checks: dict[str, bool] = {"exit status 0": proc.returncode == 0}
    # Start-up (plugins loading, DDS discovery, the rings filling) takes wall time, not a share of
    # the run: a short release run at 200x real time is over in seconds, and a loaded machine
    # stretches the start-up alone past a third of it.
    warm = max(args.warmup_fraction * wall_s, min(args.warmup_min_s, 0.6 * wall_s))
    if args.sanitizer == "address":
        # Under ASan resident memory also holds the allocator's quarantine (capped at 1 MB by
        # quarantine_size_mb above) and its per-thread caches, which fill during the first part of
        # the run and are then recycled: judged over the second half, where a leak or a buffer
        # that keeps growing still shows and the allocator's own filling no longer does.
        warm = max(warm, 0.5 * wall_s)
    # The process's exit is not the pipeline's memory: its teardown frees the rings, then
    # LeakSanitizer's own scan allocates some 8 MB (sampled at 20 Hz under two CPU hogs: 78 -> 71 ->
    # 79 MB in the last 0.1 s; with detect_leaks=0 only the drop). A sample that caught that scan
    # and not the drop before it read as 7.3 MB of growth (a make test run, 17:58 on 2026-12-21).
    running = [s for s in sampler.samples if s[0] <= wall_s - EXIT_S] or sampler.samples
    result["memory"] = soaklib.memory_verdict(running, warm, args.bound_kb, args.bound_fraction)
    result["memory"]["warmup_s"] = round(warm, 1)
    checks["memory flat"] = bool(result["memory"].get("flat"))
    rows = soaklib.diagnostics_or_error(record_dir, result)
    if rows:
        final = rows[-1]
        expected_cycles = int(duration_s * args.rate_hz)
        result["final_diagnostics"] = {
            "records": len(rows), "cycles": final.cycles, "expected_cycles": expected_cycles,
            "misses": final.misses, "skipped_periods": final.skipped_periods,
            "exec_mean_ns": final.exec_mean_ns, "exec_max_ns": final.exec_max_ns,
            "lockstep": bool(final.realtime & 0x08), "failovers": final.failovers, "active": final.active,
        }
        result["accounting"] = soaklib.accounting(final, cfg.sink_ring)
        checks["lockstep"] = bool(final.realtime & 0x08)
        # The span ends when the sim is past duration_s; allow the last partial second.
        checks["whole span processed"] = final.cycles >= expected_cycles - int(args.rate_hz)
        # On the data's clock no cycle can be late; what the monitor counts as a miss in lockstep is
        # a cycle that took longer than one period of wall time (a loaded machine, ASan): reported,
        # not judged. A lost cycle would show as a skipped period or as cycles short of the span.
        checks["no skipped period"] = final.skipped_periods == 0
        checks["rings balance"] = result["accounting"]["ok"]
        checks["no source drops"] = all(s.dropped == 0 for s in final.sources)
        checks["counters only grow"] = soaklib.monotone_counters(rows)
        checks[f"failovers = {args.expect_failovers}"] = final.failovers == args.expect_failovers
    else:
        checks["diagnostics recorded"] = False
    return soaklib.conclude(result, checks, tmp, args.keep, {"log_tail": log_text})


def table(r: dict) -> list[str]:
    m, w = r["memory"], 34
    out = [f"== insd lockstep soak: {r['sim_hours']} simulated h, sanitizer {r['sanitizer']}, build {r['build']}",
           f"   {r['pipeline']}",
           f"   rates (Hz): {r['rates_hz']}",
           f"   before: {r['uptime_before']}",
           f"   after:  {r['uptime_after']}   (shared machine: other engineers' builds run meanwhile)",
           f"{'wall time':<{w}}{r['wall_s']} s ({r['speed_x_realtime']}x real time)"]
    if r.get("insd_cpu_s"):
        out.append(f"{'insd CPU time (user/system)':<{w}}{r['insd_cpu_s']['user']:.1f} / "
                   f"{r['insd_cpu_s']['system']:.1f} s")
    out.append(f"{'exit status':<{w}}{r['exit_status']}"
               f"{'  (LeakSanitizer report in the log)' if r['leaks_reported'] else ''}")
    if "start" in m:
        for k in ("start", "mid", "end"):
            out.append(f"{'VmRSS / VmHWM ' + k + ' (t = ' + str(m[k]['t_s']) + ' s)':<{w}}"
                       f"{m[k]['vmrss_kb']} / {m[k]['vmhwm_kb']} kB")
        out.append(f"{'VmRSS growth after ' + str(m['warmup_s']) + ' s':<{w}}{m['growth_kb']} kB (bound "
                   f"{m['bound_kb']} kB), slope {m['slope_kb_per_h']} kB per wall hour, {m['samples']} samples"
                   f"{' (second half: ASan)' if r['sanitizer'] == 'address' else ''}")
    elif "reason" in m:
        out.append(f"{'VmRSS':<{w}}not judged: {m['reason']}")
    d = r.get("final_diagnostics")
    if d:
        out += [f"{'cycles (expected)':<{w}}{d['cycles']} ({d['expected_cycles']})",
                f"{'skipped periods':<{w}}{d['skipped_periods']}",
                f"{'cycles over one wall period':<{w}}{d['misses']} (counted as misses; load, not lateness)",
                f"{'cycle exec mean / max':<{w}}{d['exec_mean_ns'] / 1e3:.1f} / {d['exec_max_ns'] / 1e3:.1f} us",
                f"{'failovers (active)':<{w}}{d['failovers']} ({d['active']})"]
        out += soaklib.ring_lines(r["accounting"], w)
    return out + soaklib.check_lines(r, w)


if __name__ == "__main__":
    ARGS = parse_args()
    RESULT = run(ARGS)
    sys.exit(soaklib.finish(RESULT, table(RESULT), ARGS.json))
