#!/usr/bin/env python3
"""uav_drag_figures: the drag fusion's figures through the service, before (drag off) and after.

    tests/ins/uav_drag_figures.py --build build/release FLIGHT_DIR... [--set KEY=VALUE]...

For each flight (an ASL data set such as build/release/uav-data/nav/uav_survey) and each of
drag = "off" and "auto" (the flights declare vehicle = "multirotor"), runs bin/insd (replay at
speed "max" -> ekf -> recorder), scores the recording with bin/insd-eval --json (horizontal,
vertical, velocity, attitude RMSE), and computes what insd-eval does not report yet: the
horizontal error at the end of each GNSS gap longer than 5 s (the last nav0 row before the first
fix after the gap, against the truth interpolated at its time). --set adds [estimator.ekf.ins]
keys to both runs (TOML values).
"""
import argparse
import bisect
import csv
import json
import math
import os
import subprocess
import sys
import tempfile


def config_text(dataset, recording, drag, extra):
    lines = "\n".join(extra)
    drag_line = f'drag = "{drag}"\n' if drag != "default" else ""
    return f"""[runtime]
rate_hz = 100
lock_memory = false
mode = "lockstep"

[[source]]
plugin = "replay"
path = "{dataset}"
speed = "max"

[estimator]
primary = "ekf"

[estimator.ekf.ins]
{drag_line}{lines}

[[sink]]
plugin = "recorder"
path = "{recording}"
raw = false
"""


def read_rows(path):
    with open(path) as f:
        r = csv.reader(f)
        header = [h.strip().lstrip("#").split(" [")[0] for h in next(r)]
        return header, [row for row in r if row]


def gnss_gaps_ns(dataset, min_gap_s=5.0):
    times = []
    with open(os.path.join(dataset, "gnss0", "nmea.log")) as f:
        for line in f:
            t = line.split(",", 1)[0]
            if t.isdigit() and ("GGA" in line):
                times.append(int(t))
    return [(a, b) for a, b in zip(times, times[1:]) if (b - a) * 1e-9 > min_gap_s]


def outage_end_errors(dataset, recording):
    th, trows = read_rows(os.path.join(dataset, "state_groundtruth_estimate0", "data.csv"))
    it, ix, iy = th.index("timestamp"), th.index("p_RS_R_x"), th.index("p_RS_R_y")
    tt = [int(r[it]) for r in trows]
    nh, nrows = read_rows(os.path.join(recording, "nav0", "data.csv"))
    jt, jx, jy = nh.index("timestamp"), nh.index("p_RS_R_x"), nh.index("p_RS_R_y")
    nt = [int(r[jt]) for r in nrows]
    out = []
    for start, end in gnss_gaps_ns(dataset):
        k = bisect.bisect_left(nt, end) - 1
        if k < 0:
            continue
        t = nt[k]
        j = min(max(bisect.bisect_left(tt, t), 1), len(tt) - 1)
        f = (t - tt[j - 1]) / max(1, tt[j] - tt[j - 1])
        tx = float(trows[j - 1][ix]) * (1 - f) + float(trows[j][ix]) * f
        ty = float(trows[j - 1][iy]) * (1 - f) + float(trows[j][iy]) * f
        ex, ey = float(nrows[k][jx]) - tx, float(nrows[k][jy]) - ty
        out.append({"gap_s": round((end - start) * 1e-9, 1), "end_error_m": math.hypot(ex, ey)})
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True)
    ap.add_argument("--set", action="append", default=[], help="[estimator.ekf.ins] KEY=VALUE (TOML)")
    ap.add_argument("--drag", default="off,auto", help="the drag settings to run (comma separated; 'default': no drag key, as a build before it)")
    ap.add_argument("flights", nargs="+")
    args = ap.parse_args()
    build = os.path.abspath(args.build)
    env = dict(os.environ, INSD_PLUGIN_PATH=os.path.join(build, "lib", "insd", "plugins"))
    work = tempfile.mkdtemp(prefix="uav-drag-")
    print(f"{'flight':<16} {'drag':<5} {'horiz m':>8} {'h.max m':>8} {'vert m':>7} {'vel m/s':>8} "
          f"{'att deg':>8} {'head deg':>8}  outage end m")
    for flight in args.flights:
        flight = os.path.abspath(flight)
        name = os.path.basename(flight.rstrip("/"))
        for drag in args.drag.split(","):
            rec = os.path.join(work, f"{name}_{drag}")
            cfg = rec + ".toml"
            with open(cfg, "w") as f:
                f.write(config_text(flight, rec, drag, [s.replace("=", " = ", 1) for s in args.set]))
            with open(rec + ".log", "w") as log:
                rc = subprocess.run([os.path.join(build, "bin", "insd"), "--config", cfg], stdout=log,
                                    stderr=subprocess.STDOUT, env=env).returncode
            if rc != 0:
                sys.exit(f"insd exit {rc} on {cfg} (see {rec}.log)")
            ev = subprocess.run([os.path.join(build, "bin", "insd-eval"), "--truth", flight, "--estimate", rec,
                                 "--json"], capture_output=True, text=True, env=env)
            s = json.loads(ev.stdout)
            ends = " ".join(f"{o['end_error_m']:.2f} ({o['gap_s']} s)" for o in outage_end_errors(flight, rec))
            g = lambda k: s.get(k) if s.get(k) is not None else float("nan")
            print(f"{name:<16} {drag:<5} {g('horizontal_rmse_m'):8.2f} {g('horizontal_max_m'):8.2f} "
                  f"{g('vertical_rmse_m'):7.2f} {g('velocity_rmse_m_s'):8.3f} {g('total_rmse_deg'):8.2f} "
                  f"{g('heading_rmse_deg'):8.2f}  {ends}", flush=True)


if __name__ == "__main__":
    main()
