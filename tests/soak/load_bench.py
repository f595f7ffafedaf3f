#!/usr/bin/env python3
"""Load benchmark: insd's full real-time pipeline (sim IMU 1 kHz + GNSS 10 Hz -> ekf + complementary
fallback -> recorder raw + dds on loopback) for DURATION seconds (default 600) with its estimator
thread pinned to one core at SCHED_FIFO, `stress-ng --cpu 1` loading the other core, and
`cyclictest` at the same SCHED_FIFO priority on the estimator's core for the same span.

cyclictest and insd's estimator SHARE the core and the priority: neither can preempt the other
(FIFO at equal priority runs until it blocks), so each one's wake-up latency includes the other's
execution. That is the conservative reading of "the same conditions".

Reports deadline misses, skipped periods, wake-up latency percentiles from insd's histogram (log2
bins: a percentile is known to a factor of 2, reported as its bin's upper edge) beside cyclictest's
(1 us bins), drops per ring from the final Diagnostics record, CPU per core (/proc/stat deltas) and
insd's CPU time (/proc/<pid>/stat), VmRSS/VmHWM 10 s after start and at the end. One table on
stdout, the same figures as JSON (--json).
"""
from __future__ import annotations

import argparse
import json
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
import soaklib  # noqa: E402

LATENCY_BINS = 24  # interfaces/insd/records.hpp kLatencyBins: bin i holds [2^(i+7), 2^(i+8)) ns, bin 0 from 0
CYCLICTEST_MAX_US = 20000
PERCENTILES = (50.0, 99.0, 99.9)


def parse_args() -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--build", default=os.environ.get("BUILD", str(soaklib.SOURCE_DIR / "build" / "release")))
    p.add_argument("--duration", type=float, default=float(os.environ.get("DURATION", "600")),
                   help="wall seconds of the run (default 600, env DURATION)")
    ncpu = os.cpu_count() or 1
    p.add_argument("--estimator-cpu", type=int, default=ncpu - 1, help="core of insd's estimator and cyclictest")
    p.add_argument("--stress-cpu", type=int, default=0 if ncpu > 1 else -1, help="core stress-ng loads")
    p.add_argument("--priority", type=int, default=80, help="SCHED_FIFO priority of both")
    p.add_argument("--rate-hz", type=float, default=float(os.environ.get("RATE_HZ", "1000")),
                   help="estimator cycle (default 1000 Hz: one cycle per IMU sample)")
    p.add_argument("--imu-rate-hz", type=float, default=1000.0)
    p.add_argument("--mag-rate-hz", type=float, default=100.0)
    p.add_argument("--gps-rate-hz", type=float, default=10.0)
    p.add_argument("--bound-kb", type=int, default=2048, help="allowed VmRSS growth from 10 s to the end ...")
    p.add_argument("--bound-fraction", type=float, default=0.05, help="... or this share of it, if larger")
    p.add_argument("--json", help="write the figures here")
    p.add_argument("--keep", action="store_true", help="keep the temporary folder")
    p.add_argument("--write-config", metavar="FILE",
                   help="only write the run's insd config to FILE (recording into FILE's folder) and exit: "
                        "tests/bench/footprint_bench.cpp measures insd on the same pipeline")
    return p.parse_args()


def ensure_tools() -> None:
    missing = [pkg for tool, pkg in (("stress-ng", "stress-ng"), ("cyclictest", "rt-tests")) if not shutil.which(tool)]
    if not missing:
        return
    if os.geteuid() != 0:
        soaklib.fail(f"missing {' '.join(missing)}: sudo apt-get install -y {' '.join(missing)}")
    print(f"installing {' '.join(missing)} with apt-get", flush=True)
    env = dict(os.environ, DEBIAN_FRONTEND="noninteractive")
    if subprocess.run(["apt-get", "install", "-y", *missing], env=env, check=False).returncode != 0:
        subprocess.run(["apt-get", "update"], env=env, check=False)
        if subprocess.run(["apt-get", "install", "-y", *missing], env=env, check=False).returncode != 0:
            soaklib.fail(f"apt-get could not install {' '.join(missing)}")


# ------------------------------------------------------------------------------------------------
# Latency histograms


def insd_bin_edges_ns(i: int) -> tuple[int, int | None]:
    low = 0 if i == 0 else 1 << (i + 7)
    return low, (None if i == LATENCY_BINS - 1 else 1 << (i + 8))


def insd_percentiles_us(hist: list[int]) -> dict:
    """Percentiles of insd's log2 wake-up histogram, as the upper edge of the bin they fall in."""
    total = sum(hist)
    out: dict = {"samples": total}
    for q in PERCENTILES:
        need = q / 100.0 * total
        running = 0
        for i, n in enumerate(hist):
            running += n
            if total and running >= need:
                hi = insd_bin_edges_ns(i)[1]
                out[f"p{q:g}"] = f"< {hi / 1e3:g}" if hi else f">= {insd_bin_edges_ns(i)[0] / 1e3:.0f}"
                break
    return out


def last_insd_diagnostics(echo_log: pathlib.Path) -> dict | None:
    """The insd_diagnostics sample with the most cycles that insd-echo printed (the final one)."""
    best = None
    if not echo_log.exists():
        return None
    for line in echo_log.read_text(encoding="utf-8", errors="replace").splitlines():
        try:
            sample = json.loads(line)
        except json.JSONDecodeError:
            continue
        data = sample.get("data") if isinstance(sample, dict) else None  # insd-echo --json: {topic, ..., data}
        d = data.get("deadline") if isinstance(data, dict) else None
        if d and (best is None or d.get("cycles", 0) >= best["deadline"].get("cycles", 0)):
            best = data
    return best


def parse_cyclictest_hist(path: pathlib.Path) -> dict:
    """cyclictest -h: one line per microsecond 'US COUNT', then '# Min Latencies: ...' etc."""
    counts: list[tuple[int, int]] = []
    summary: dict = {}
    for line in path.read_text(encoding="ascii", errors="replace").splitlines():
        if line.startswith("#"):
            key, _, value = line[1:].partition(":")
            fields = value.split()
            if fields and fields[0].isdigit():
                summary[key.strip()] = int(fields[0])
            continue
        parts = line.split()
        if len(parts) >= 2 and parts[0].isdigit():
            counts.append((int(parts[0]), int(parts[1])))
    overflows = summary.get("Histogram Overflows", 0)
    total = sum(n for _, n in counts) + overflows
    out: dict = {"samples": total, "min_us": summary.get("Min Latencies"), "avg_us": summary.get("Avg Latencies"),
                 "max_us": summary.get("Max Latencies"), "overflows_above_us": CYCLICTEST_MAX_US,
                 "overflows": overflows}
    for q in PERCENTILES:
        need = q / 100.0 * total
        running = 0
        value: str = f"> {CYCLICTEST_MAX_US}"
        for us, n in counts:
            running += n
            if total and running >= need:
                value = str(us)
                break
        out[f"p{q:g}"] = value
    return out


# ------------------------------------------------------------------------------------------------


def pipeline_config(args: argparse.Namespace, record_dir: pathlib.Path) -> soaklib.PipelineConfig:
    return soaklib.PipelineConfig(
        lockstep=False, duration_s=0.0, imu_rate_hz=args.imu_rate_hz, mag_rate_hz=args.mag_rate_hz,
        gps_rate_hz=args.gps_rate_hz, rate_hz=args.rate_hz, record_dir=record_dir, raw=True,
        domain=soaklib.domain_for_run(), estimator_cpu=args.estimator_cpu, priority=args.priority)


def run(args: argparse.Namespace) -> dict:
    build = soaklib.find_build(args.build)
    ensure_tools()
    tmp = pathlib.Path(tempfile.mkdtemp(prefix="insd-load-"))
    record_dir = tmp / "record"
    cfg = pipeline_config(args, record_dir)
    domain = cfg.domain
    config_path = tmp / "load.toml"
    config_path.write_text(soaklib.config_toml(cfg), encoding="utf-8")
    period_us = int(round(1e6 / args.rate_hz))
    dur = args.duration
    uptime_before = soaklib.uptime_line()
    children: list[subprocess.Popen] = []
    logs = {name: open(tmp / f"{name}.log", "w", encoding="utf-8") for name in ("stress", "insd", "cyclictest", "echo")}
    try:
        if args.stress_cpu >= 0:
            children.append(subprocess.Popen(
                ["stress-ng", "--cpu", "1", "--taskset", str(args.stress_cpu), "--timeout", f"{int(dur) + 30}s",
                 "--metrics-brief"], stdout=logs["stress"], stderr=subprocess.STDOUT))
        echo = None
        if build.echo:
            echo = subprocess.Popen(
                [str(build.echo), "--topic", "insd_diagnostics", "--json", "--domain", str(domain),
                 "--cyclone-config", str(soaklib.SOURCE_DIR / "config" / "cyclonedds-loopback.xml"),
                 "--duration", str(dur + 20)], stdout=logs["echo"], stderr=subprocess.STDOUT)
            children.append(echo)
            time.sleep(1.0)  # discovered before insd's first Diagnostics
        insd = subprocess.Popen([str(build.insd), "--config", str(config_path), "--duration", str(dur)],
                                stdout=logs["insd"], stderr=subprocess.STDOUT, env=soaklib.insd_env(build))
        children.append(insd)
        cyclic = subprocess.Popen(
            ["cyclictest", "-m", "-q", "--policy=fifo", "-p", str(args.priority), "-a", str(args.estimator_cpu),
             "-t", "1", "-i", str(period_us), "-D", f"{int(dur)}s", "-h", str(CYCLICTEST_MAX_US),
             f"--histfile={tmp / 'cyclictest.hist'}"], stdout=logs["cyclictest"], stderr=subprocess.STDOUT)
        children.append(cyclic)
        t0 = time.monotonic()
        sampler = soaklib.MemorySampler(insd.pid, 1.0)
        stat_start = cpu_start = None
        stat_end = cpu_end = None
        while insd.poll() is None:
            now = time.monotonic() - t0
            stat, cpu = soaklib.read_proc_stat(), soaklib.read_cpu_time_s(insd.pid)
            if now >= 10.0 and stat_start is None and cpu is not None:
                stat_start, cpu_start, t_start = stat, cpu, now
            if stat_start is not None and cpu is not None:
                stat_end, cpu_end, t_end = stat, cpu, now
            time.sleep(0.5)
        sampler.stop()
        cyclic.wait(timeout=dur + 60)
        if echo:
            time.sleep(2.0)  # the final Diagnostics sample on its way
            echo.terminate()
            echo.wait(timeout=10)
    finally:
        for c in children:
            if c.poll() is None:
                c.terminate()
                c.wait(timeout=10)
        for f in logs.values():
            f.close()
    result: dict = {
        "kind": "load-realtime",
        "build": str(pathlib.Path(args.build).resolve()),
        "duration_s": dur,
        "pipeline": "sim (real time) -> ekf (primary) + complementary (fallback) -> recorder (raw) + dds (loopback)",
        "rates_hz": {"imu": args.imu_rate_hz, "mag": args.mag_rate_hz, "gps": args.gps_rate_hz,
                     "estimator": args.rate_hz},
        "cores": {"estimator_and_cyclictest": args.estimator_cpu, "stress_ng": args.stress_cpu,
                  "shared": "insd's estimator and cyclictest share this core at the same SCHED_FIFO priority"},
        "priority": args.priority,
        "uptime_before": uptime_before,
        "uptime_after": soaklib.uptime_line(),
        "insd_exit_status": insd.returncode,
    }
    checks: dict[str, bool] = {"insd exit status 0": insd.returncode == 0}
    if stat_start and stat_end:
        span = t_end - t_start
        result["cpu_busy_percent"] = {"span_s": round(span, 1), **soaklib.cpu_busy_percent(stat_start, stat_end)}
        user, system = cpu_end[0] - cpu_start[0], cpu_end[1] - cpu_start[1]
        result["insd_cpu"] = {"user_s": round(user, 2), "system_s": round(system, 2),
                              "percent_of_one_core": round(100.0 * (user + system) / span, 1) if span else None}
    result["memory"] = soaklib.memory_verdict(sampler.samples, 10.0, args.bound_kb, args.bound_fraction)
    checks["memory flat"] = bool(result["memory"].get("flat"))
    rows = soaklib.diagnostics_or_error(record_dir, result)
    if rows:
        f = rows[-1]
        result["deadline"] = {"cycles": f.cycles, "misses": f.misses, "skipped_periods": f.skipped_periods,
                              "longest_miss_run": f.longest_miss_run, "wake_mean_us": f.wake_mean_ns / 1e3,
                              "wake_max_us": f.wake_max_ns / 1e3, "exec_mean_us": f.exec_mean_ns / 1e3,
                              "exec_max_us": f.exec_max_ns / 1e3, "fifo": bool(f.realtime & 0x01),
                              "memory_locked": bool(f.realtime & 0x02), "pinned": bool(f.realtime & 0x04),
                              "priority": f.priority, "failovers": f.failovers}
        result["accounting"] = soaklib.accounting(f, cfg.sink_ring)
        checks["rings balance"] = result["accounting"]["ok"]
        checks["estimator FIFO, pinned"] = bool(f.realtime & 0x01) and bool(f.realtime & 0x04)
        # Load changes when the estimator runs, never what it computes: a failover under load is a bug.
        checks["no failover"] = f.failovers == 0
    else:
        checks["diagnostics recorded"] = False
    diag = last_insd_diagnostics(tmp / "echo.log")
    if diag:
        hist = [int(x) for x in diag["deadline"]["wake_hist"]]
        result["insd_wake_us"] = {"source": "insd_diagnostics topic via insd-echo (log2 bins: factor-2 resolution)",
                                  **insd_percentiles_us(hist),
                                  "max": diag["deadline"]["wake_max_ns"] / 1e3, "hist_log2": hist}
        exec_hist = [int(x) for x in diag["deadline"]["exec_hist"]]
        result["insd_exec_us"] = {**insd_percentiles_us(exec_hist), "max": diag["deadline"]["exec_max_ns"] / 1e3}
    else:
        result["insd_wake_us"] = {"source": "none: insd-echo missing or no Diagnostics sample received"}
    hist_path = tmp / "cyclictest.hist"
    if hist_path.exists():
        result["cyclictest_us"] = {"source": f"cyclictest -h {CYCLICTEST_MAX_US} (1 us bins)",
                                   **parse_cyclictest_hist(hist_path)}
        checks["cyclictest ran"] = result["cyclictest_us"]["samples"] > 0
    else:
        checks["cyclictest ran"] = False
    def read(name: str) -> str:
        return (tmp / name).read_text(encoding="utf-8", errors="replace")
    return soaklib.conclude(result, checks, tmp, args.keep,
                            {"log_tail": read("insd.log"), "cyclictest_log_tail": read("cyclictest.log")})


def table(r: dict) -> list[str]:
    w = 36
    out = [f"== insd load benchmark: {r['duration_s']:g} s real time, build {r['build']}",
           f"   {r['pipeline']}; rates (Hz) {r['rates_hz']}",
           f"   estimator + cyclictest on CPU {r['cores']['estimator_and_cyclictest']} (SHARED core, both SCHED_FIFO "
           f"{r['priority']}); stress-ng --cpu 1 on CPU {r['cores']['stress_ng']}",
           f"   before: {r['uptime_before']}",
           f"   after:  {r['uptime_after']}   (shared machine: other engineers' builds run meanwhile)"]
    d = r.get("deadline")
    if d:
        out += [f"{'cycles / misses / skipped periods':<{w}}{d['cycles']} / {d['misses']} / {d['skipped_periods']} "
                f"(longest miss run {d['longest_miss_run']})",
                f"{'estimator FIFO / mlock / pinned':<{w}}{d['fifo']} (prio {d['priority']}) / {d['memory_locked']} / "
                f"{d['pinned']}; failovers {d['failovers']}",
                f"{'cycle exec mean / max':<{w}}{d['exec_mean_us']:.1f} / {d['exec_max_us']:.1f} us"]
    wk, c = r.get("insd_wake_us", {}), r.get("cyclictest_us", {})
    out.append(f"{'wake-up latency (us)':<{w}}{'insd (log2 bins)':>18}{'cyclictest (1 us)':>20}")
    for k in ("p50", "p99", "p99.9", "max"):
        out.append(f"{'  ' + k:<{w}}{str(wk.get(k, '-')):>18}{str(c.get(k if k != 'max' else 'max_us', '-')):>20}")
    out.append(f"{'  samples':<{w}}{str(wk.get('samples', '-')):>18}{str(c.get('samples', '-')):>20}")
    out += soaklib.ring_lines(r.get("accounting", {}), w)
    if "cpu_busy_percent" in r:
        busy = {k: v for k, v in r["cpu_busy_percent"].items() if k != "span_s"}
        out += [f"{'CPU busy % (10 s .. end)':<{w}}{busy}",
                f"{'insd CPU time user / system':<{w}}{r['insd_cpu']['user_s']} / {r['insd_cpu']['system_s']} s "
                f"({r['insd_cpu']['percent_of_one_core']} % of one core)"]
    m = r["memory"]
    if "start" in m:
        out += [f"{'VmRSS / VmHWM at 10 s':<{w}}{m['start']['vmrss_kb']} / {m['start']['vmhwm_kb']} kB",
                f"{'VmRSS / VmHWM at the end':<{w}}{m['end']['vmrss_kb']} / {m['end']['vmhwm_kb']} kB",
                f"{'VmRSS growth':<{w}}{m['growth_kb']} kB (flat: <= {m['bound_kb']} kB) -> "
                f"{'flat' if m['flat'] else 'GROWING'}"]
    elif "reason" in m:
        out.append(f"{'VmRSS':<{w}}not judged: {m['reason']}")
    return out + soaklib.check_lines(r, w)


if __name__ == "__main__":
    ARGS = parse_args()
    if ARGS.write_config:
        CONFIG = pathlib.Path(ARGS.write_config)
        CONFIG.write_text(soaklib.config_toml(pipeline_config(ARGS, CONFIG.parent / "record")), encoding="utf-8")
        sys.exit(0)
    RESULT = run(ARGS)
    sys.exit(soaklib.finish(RESULT, table(RESULT), ARGS.json))
