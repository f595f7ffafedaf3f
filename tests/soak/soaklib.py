"""Shared pieces of insd's load benchmark (load_bench.py) and lockstep soak (soak.py).

Both scripts drive the real insd binary with the real plugins (sim -> ekf + complementary ->
recorder + dds) from a config written into a temporary folder, watch the process from outside
through /proc, and judge the run from the last Diagnostics record the recorder wrote
(diagnostics0/data.csv). Only the Python standard library is used, so the scripts run on a bare
companion computer as well as in CI.
"""
from __future__ import annotations

import dataclasses
import json
import os
import pathlib
import shutil
import subprocess
import sys
import threading
import time
import tomllib

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]
CLK_TCK = os.sysconf("SC_CLK_TCK")
PAGE_KB = os.sysconf("SC_PAGE_SIZE") // 1024


def fail(message: str) -> None:
    print(f"{pathlib.Path(sys.argv[0]).name}: {message}", file=sys.stderr)
    sys.exit(2)


@dataclasses.dataclass
class Build:
    insd: pathlib.Path
    plugin_dir: pathlib.Path
    echo: pathlib.Path | None  # insd-echo, for the Diagnostics topic (histograms); optional


def find_build(build_dir: str) -> Build:
    root = pathlib.Path(build_dir).resolve()
    insd = root / "bin" / "insd"
    plugins = root / "lib" / "insd" / "plugins"
    if not insd.is_file():
        fail(f"no insd binary at {insd}: build it first (make release, or cmake --build {root} --target insd)")
    for name in ("sim", "ekf", "complementary", "recorder", "dds"):
        if not (plugins / f"libinsd_{name}.so").is_file():
            fail(f"plugin {name} missing in {plugins}: build target insd_plugin_{name}")
    echo = root / "bin" / "insd-echo"
    return Build(insd, plugins, echo if echo.is_file() else None)


@dataclasses.dataclass
class PipelineConfig:
    """The load/soak pipeline's knobs; everything else keeps the plugins' defaults."""
    lockstep: bool
    duration_s: float           # simulated seconds (lockstep); 0 = until --duration (real time)
    imu_rate_hz: float
    mag_rate_hz: float
    gps_rate_hz: float
    rate_hz: float              # estimator cycle
    record_dir: pathlib.Path
    raw: bool                   # recorder also writes the raw sensor streams
    domain: int                 # DDS domain: its own, so runs of other engineers do not mix in
    estimator_cpu: int = -1
    priority: int = 80
    lock_memory: bool = True
    diagnostics_period_s: float = 1.0
    sink_ring: int = 4096


def default_calibration_toml() -> str:
    """The compass calibration config/default.toml gives the sim's robot, as a [source.calibration].

    The sim's raw field carries the robot's hard and soft iron; without its calibration the ekf
    rejects every magnetometer reading as disturbed (heading from GNSS alone) while the
    complementary fallback follows the distorted field 9-13 deg off, and at 1 kHz the supervisor
    failed over four times in the first 35 s on their disagreement: a pipeline nobody deploys.
    """
    with open(SOURCE_DIR / "config" / "default.toml", "rb") as f:
        calibration = tomllib.load(f)["source"][0]["calibration"]
    # JSON's numbers, arrays and strings are TOML's too.
    return "[source.calibration]\n" + "".join(f"{k} = {json.dumps(v)}\n" for k, v in calibration.items())


def config_toml(c: PipelineConfig) -> str:
    speed = '"max"' if c.lockstep else "1.0"
    calibration = default_calibration_toml()
    cyclone = SOURCE_DIR / "config" / "cyclonedds-loopback.xml"
    return f"""# Written by tests/soak: sim -> ekf (+ complementary fallback) -> recorder + dds on loopback.
[runtime]
rate_hz = {c.rate_hz}
priority = {c.priority}
cpu = {c.estimator_cpu}
lock_memory = {str(c.lock_memory).lower()}
mode = "{'lockstep' if c.lockstep else 'realtime'}"
diagnostics_period_s = {c.diagnostics_period_s}
log_level = "warn"

[[source]]
plugin = "sim"
name = "sim"
speed = {speed}
duration_s = {c.duration_s}
random_seed = 1
imu_rate_hz = {c.imu_rate_hz}
mag_rate_hz = {c.mag_rate_hz}
gps_rate_hz = {c.gps_rate_hz}
gps_via_nmea = true
ring_capacity = 4096

{calibration}
[estimator]
primary = "ekf"
fallback = "complementary"

[estimator.ekf]
gravity_m_s2 = 9.7715

[estimator.complementary]
gravity_m_s2 = 9.7715

[[sink]]
plugin = "recorder"
name = "recorder"
path = "{c.record_dir}"
raw = {str(c.raw).lower()}
ring_capacity = {c.sink_ring}

[[sink]]
plugin = "dds"
name = "dds"
domain = {c.domain}
cyclone_config = "{cyclone}"
ring_capacity = {c.sink_ring}
"""


def domain_for_run() -> int:
    # Domains 0..232 are valid; keep clear of 0 (the default every other test uses).
    return 100 + os.getpid() % 120


def insd_env(build: Build, extra: dict[str, str] | None = None) -> dict[str, str]:
    env = dict(os.environ)
    env["INSD_PLUGIN_PATH"] = str(build.plugin_dir)
    if extra:
        env.update(extra)
    return env


# ------------------------------------------------------------------------------------------------
# /proc readings


def read_status_kb(pid: int) -> dict[str, int]:
    """VmRSS and VmHWM of a process in kB (empty once it has gone)."""
    out: dict[str, int] = {}
    try:
        with open(f"/proc/{pid}/status", encoding="ascii") as f:
            for line in f:
                key, _, rest = line.partition(":")
                if key in ("VmRSS", "VmHWM"):
                    out[key] = int(rest.split()[0])
    except (FileNotFoundError, ProcessLookupError):
        pass
    return out


def read_cpu_time_s(pid: int) -> tuple[float, float] | None:
    """(user, system) CPU seconds of a process, all its threads, from /proc/<pid>/stat."""
    try:
        with open(f"/proc/{pid}/stat", encoding="ascii") as f:
            text = f.read()
    except (FileNotFoundError, ProcessLookupError):
        return None
    fields = text[text.rindex(")") + 2:].split()  # the command name may hold spaces
    return int(fields[11]) / CLK_TCK, int(fields[12]) / CLK_TCK  # utime, stime (fields 14, 15)


def read_proc_stat() -> dict[str, list[int]]:
    """Per-CPU jiffies (user nice system idle iowait irq softirq steal) from /proc/stat."""
    cpus: dict[str, list[int]] = {}
    with open("/proc/stat", encoding="ascii") as f:
        for line in f:
            if line.startswith("cpu"):
                parts = line.split()
                cpus[parts[0]] = [int(x) for x in parts[1:9]]
    return cpus


def cpu_busy_percent(before: dict[str, list[int]], after: dict[str, list[int]]) -> dict[str, float]:
    busy: dict[str, float] = {}
    for cpu, a in after.items():
        b = before.get(cpu)
        if b is None:
            continue
        delta = [x - y for x, y in zip(a, b)]
        total = sum(delta)
        idle = delta[3] + delta[4]
        busy[cpu] = round(100.0 * (total - idle) / total, 1) if total > 0 else 0.0
    return busy


def uptime_line() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True, check=False).stdout.strip()


class MemorySampler:
    """Samples a process's VmRSS/VmHWM every period_s on a thread of its own."""

    def __init__(self, pid: int, period_s: float):
        self.pid = pid
        self.period_s = period_s
        self.samples: list[tuple[float, int, int]] = []  # (seconds since start, VmRSS kB, VmHWM kB)
        self._t0 = time.monotonic()
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._stop.is_set():
            s = read_status_kb(self.pid)
            if "VmRSS" in s:
                self.samples.append((time.monotonic() - self._t0, s["VmRSS"], s.get("VmHWM", 0)))
            self._stop.wait(self.period_s)

    def stop(self) -> None:
        self._stop.set()
        self._thread.join()

    def at(self, t_s: float) -> tuple[float, int, int] | None:
        """The first sample at or after t_s (or the last one)."""
        for s in self.samples:
            if s[0] >= t_s:
                return s
        return self.samples[-1] if self.samples else None


def slope_kb_per_unit(points: list[tuple[float, float]]) -> float:
    """Least-squares slope of y over x."""
    n = len(points)
    if n < 2:
        return 0.0
    mx = sum(p[0] for p in points) / n
    my = sum(p[1] for p in points) / n
    sxx = sum((p[0] - mx) ** 2 for p in points)
    if sxx == 0:
        return 0.0
    return sum((p[0] - mx) * (p[1] - my) for p in points) / sxx


MIN_MEMORY_SAMPLES = 4  # after warm-up, for a start, a middle and an end that are not one reading


def memory_verdict(samples: list[tuple[float, int, int]], warmup_s: float, bound_kb: int,
                   bound_fraction: float) -> dict:
    """Flat = RSS after warm-up grows by at most max(bound_kb, bound_fraction * RSS at warm-up).

    Start is the first sample at or after warm-up (allocations made while the plugins start and
    the rings and DDS fill are not a leak); end is the last sample; the slope is fitted to every
    sample after warm-up.
    """
    after = [s for s in samples if s[0] >= warmup_s]
    if len(after) < MIN_MEMORY_SAMPLES:
        # A run shorter than a few sampling periods has nothing to judge: a 1 h soak at 1 200x real
        # time with 5 s sampling took one sample, before exec (288 kB), and read as flat.
        return {"flat": False, "samples": len(samples),
                "reason": f"{len(after)} VmRSS samples after the {warmup_s:.1f} s warm-up, fewer than "
                          f"{MIN_MEMORY_SAMPLES}: shorten the sampling period or lengthen the run"}
    # The end is the highest reading of the last tenth: conservative, and blind to the drop at exit.
    tail = after[-max(1, len(after) // 10):]
    start, end = after[0], max(tail, key=lambda s: s[1])
    mid = after[len(after) // 2]
    bound = max(bound_kb, int(bound_fraction * start[1]))
    growth = end[1] - start[1]
    slope_s = slope_kb_per_unit([(s[0], float(s[1])) for s in after])
    return {
        "start": {"t_s": round(start[0], 1), "vmrss_kb": start[1], "vmhwm_kb": start[2]},
        "mid": {"t_s": round(mid[0], 1), "vmrss_kb": mid[1], "vmhwm_kb": mid[2]},
        "end": {"t_s": round(end[0], 1), "vmrss_kb": end[1], "vmhwm_kb": end[2]},
        "growth_kb": growth,
        "slope_kb_per_h": round(slope_s * 3600.0, 1),
        "bound_kb": bound,
        "samples": len(samples),
        "flat": growth <= bound,
    }


# ------------------------------------------------------------------------------------------------
# The recorder's diagnostics0/data.csv


@dataclasses.dataclass
class Stream:
    name: str
    records_in: int
    consumed: int
    dropped: int
    malformed: int
    rate_hz: float


def parse_streams(field: str) -> list[Stream]:
    streams = []
    for item in filter(None, field.split(";")):
        name, _, counts = item.rpartition(":")
        rin, consumed, dropped, malformed, rate = counts.split("/")
        streams.append(Stream(name, int(rin), int(consumed), int(dropped), int(malformed), float(rate or 0)))
    return streams


@dataclasses.dataclass
class DiagRow:
    t_ns: int
    cycles: int
    misses: int
    skipped_periods: int
    longest_miss_run: int
    wake_mean_ns: int
    wake_max_ns: int
    exec_mean_ns: int
    exec_max_ns: int
    realtime: int
    priority: int
    active: int
    failovers: int
    failover_reason: int
    sources: list[Stream]
    sinks: list[Stream]


def read_diagnostics(record_dir: pathlib.Path) -> list[DiagRow]:
    rows = []
    path = record_dir / "diagnostics0" / "data.csv"
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            p = line.rstrip("\n").split(",")
            ints = [int(x) for x in p[1:9]]
            rows.append(DiagRow(int(p[0]), *ints, realtime=int(p[9], 16), priority=int(p[10]),
                                active=int(p[11]), failovers=int(p[12]), failover_reason=int(p[13]),
                                sources=parse_streams(p[18]), sinks=parse_streams(p[19])))
    return rows


def diagnostics_or_error(record_dir: pathlib.Path, result: dict) -> list[DiagRow]:
    """The recorded Diagnostics rows; a missing or unreadable file is noted in result, not raised."""
    try:
        return read_diagnostics(record_dir)
    except (OSError, ValueError, IndexError) as e:
        result["diagnostics_error"] = str(e)
        return []


def accounting(final: DiagRow, sink_ring: int) -> dict:
    """records in = consumed + dropped for every ring.

    Source rings are drained by the estimator's last cycle before the final record is composed, so
    the equation must hold exactly. The final record is composed while the sink threads still drain
    their rings (it is itself one of the records in them), so a sink ring may still hold at most its
    capacity: in - consumed - dropped = in flight, 0 <= in flight <= ring capacity.
    """
    out = {"sources": [], "sinks": [], "ok": True}
    for s in final.sources:
        ok = s.records_in == s.consumed + s.dropped
        out["sources"].append({**dataclasses.asdict(s), "balanced": ok})
        out["ok"] = out["ok"] and ok
    for s in final.sinks:
        in_flight = s.records_in - s.consumed - s.dropped
        ok = 0 <= in_flight <= sink_ring
        out["sinks"].append({**dataclasses.asdict(s), "in_flight": in_flight, "balanced": ok})
        out["ok"] = out["ok"] and ok
    return out


def monotone_counters(rows: list[DiagRow]) -> bool:
    """No counter drift: every cumulative counter only grows from one Diagnostics record to the next."""
    for a, b in zip(rows, rows[1:]):
        if b.cycles < a.cycles or b.misses < a.misses or b.failovers < a.failovers:
            return False
        for sa, sb in zip(a.sources + a.sinks, b.sources + b.sinks):
            if (sb.records_in < sa.records_in or sb.consumed < sa.consumed or sb.dropped < sa.dropped
                    or sb.malformed < sa.malformed):
                return False
    return True


def conclude(result: dict, checks: dict[str, bool], tmp: pathlib.Path, keep: bool, logs: dict[str, str]) -> dict:
    """Verdict; on failure (or --keep) the logs' tails go into the result; the temporary folder goes."""
    result["checks"] = checks
    result["passed"] = all(checks.values())
    if not result["passed"] or keep:
        for key, text in logs.items():
            result[key] = text[-4000:]
    if keep:
        result["kept"] = str(tmp)
    else:
        shutil.rmtree(tmp, ignore_errors=True)
    return result


# ------------------------------------------------------------------------------------------------
# Reporting


def ring_lines(accounting_result: dict, width: int) -> list[str]:
    lines = []
    for kind in ("sources", "sinks"):
        for s in accounting_result.get(kind, []):
            extra = f", in flight {s['in_flight']}" if "in_flight" in s else ""
            lines.append(f"{'ring ' + kind[:-1] + ' ' + s['name']:<{width}}in {s['records_in']} = consumed "
                         f"{s['consumed']} + dropped {s['dropped']}{extra}; malformed {s['malformed']} -> "
                         f"{'balanced' if s['balanced'] else 'UNBALANCED'}")
    return lines


def check_lines(result: dict, width: int) -> list[str]:
    lines = [f"{'check: ' + name:<{width}}{'pass' if ok else 'FAIL'}" for name, ok in result["checks"].items()]
    lines.append(f"{'verdict':<{width}}{'PASS' if result['passed'] else 'FAIL'}")
    if not result["passed"] and "log_tail" in result:
        lines.append("-- insd log (tail) --\n" + result["log_tail"])
    return lines


def finish(result: dict, table: list[str], json_path: str | None) -> int:
    """Print the table, write the JSON, exit status 0 only when every check passed."""
    print("\n".join(table))
    if json_path:
        pathlib.Path(json_path).write_text(json.dumps(result, indent=2) + "\n", encoding="utf-8")
        print(f"figures written to {json_path}")
    return 0 if result["passed"] else 1
