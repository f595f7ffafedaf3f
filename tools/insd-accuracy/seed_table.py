"""The seed table of insd-accuracy: the ekf through the service beside the official VQF on the
seed-grade robot scenarios (plugins/sim/seed/, `cmake --build build/release --target
seed_scenarios`), per scenario: total, heading and inclination RMSE and the worst rest ("hold").

Both estimates are scored by the same code against the same truth: every IMU instant from
SETTLE_S after the start (both filters converge from their first samples in that time), not only
the moving samples (insd-eval's BROAD convention), because the seed's experiments are rests. The
error is BROAD's (libs/eval/src/attitude_error.cpp): e = q_est * q_truth^-1 in NED, heading
2 atan2(|e_z|, |e_w|), inclination 2 atan2(|(e_x, e_y)|, |(e_w, e_z)|). A hold is a stretch of
at least HOLD_MIN_S where the truth says the robot does not move; its figure is the mean total
error over the stretch (what a reading at rest shows), the table gives the worst hold.

The ekf runs as `make accuracy` runs it (replay speed "max" -> ekf -> recorder), VQF through
bin/insd-vqf (built only with -DINSD_VQF_DIR=...; without it the VQF columns are empty).

Positions: insd-eval scores the same ekf recordings (POSITION_KEYS, its --json names): the local
position's displacement from the first rest to the last against the truth's (the 1 m drive) and
its largest movement within a rest (10 minutes static), the absolute position's horizontal RMSE
beside the raw GPS's, the largest horizontal error inside the GNSS outage and at its end, and the
time from the first fix to the first position (the alignment; the tour).
"""

import json
import math
import os
import subprocess

POSITION_KEYS = ("displacement_measured_m", "displacement_true_m", "displacement_error_m", "rest_drift_max_m",
                 "horizontal_rmse_m", "gnss_horizontal_rmse_m", "gnss_gap_max_m", "gnss_gap_end_max_m",
                 "time_to_position_s")

SETTLE_S = 10.0
HOLD_MIN_S = 5.0
SETS = (("seed", "tuned on"), ("seed-heldout", "held out"))


def read_quats(path, q_col, with_moving=False):
    """{t_ns: (w, x, y, z)} (and {t_ns: moving}) from an ASL CSV whose q is at columns q_col..+3."""
    quats, moving = {}, {}
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            c = line.rstrip("\n").split(",")
            try:
                q = tuple(float(c[q_col + i]) for i in range(4))
            except (ValueError, IndexError):
                continue
            if any(math.isnan(v) for v in q):
                continue
            t = int(c[0])
            quats[t] = q
            if with_moving:
                moving[t] = c[-1].strip() == "1"
    return (quats, moving) if with_moving else quats


def quat_error(qe, qt):
    """BROAD's (total, heading, inclination) in rad of estimate qe against truth qt."""
    ew, ex, ey, ez = qe
    tw, tx, ty, tz = qt[0], -qt[1], -qt[2], -qt[3]  # conjugate
    w = ew * tw - ex * tx - ey * ty - ez * tz
    x = ew * tx + ex * tw + ey * tz - ez * ty
    y = ew * ty - ex * tz + ey * tw + ez * tx
    z = ew * tz + ex * ty - ey * tx + ez * tw
    n = math.sqrt(w * w + x * x + y * y + z * z)
    w, x, y, z = w / n, x / n, y / n, z / n
    return (2 * math.atan2(math.sqrt(x * x + y * y + z * z), abs(w)), 2 * math.atan2(abs(z), abs(w)),
            2 * math.atan2(math.sqrt(x * x + y * y), math.sqrt(w * w + z * z)))


def score(estimate, truth, moving):
    """Scores of one estimate ({t_ns: q}) against the truth, or None when nothing overlaps."""
    times = sorted(t for t in truth if t in estimate)
    if not times:
        return None
    t0 = min(truth)
    sums = [0.0, 0.0, 0.0]
    n = 0
    holds, run, run_t0 = [], [], None
    for t in times:
        if (t - t0) * 1e-9 < SETTLE_S:
            continue
        e = quat_error(estimate[t], truth[t])
        for i in range(3):
            sums[i] += e[i] * e[i]
        n += 1
        if not moving.get(t, True):
            if run_t0 is None:
                run_t0 = t
            run.append(e[0])
        else:
            if run and (t - run_t0) * 1e-9 >= HOLD_MIN_S:
                holds.append(sum(run) / len(run))
            run, run_t0 = [], None
    if run and (times[-1] - run_t0) * 1e-9 >= HOLD_MIN_S:
        holds.append(sum(run) / len(run))
    if n == 0:
        return None
    deg = 180.0 / math.pi
    return {"total_rmse_deg": math.sqrt(sums[0] / n) * deg, "heading_rmse_deg": math.sqrt(sums[1] / n) * deg,
            "inclination_rmse_deg": math.sqrt(sums[2] / n) * deg, "samples": n, "holds": len(holds),
            "worst_hold_deg": max(holds) * deg if holds else None}


def positions(insd_eval, folder, rec):
    """insd-eval's position figures (POSITION_KEYS) of a recording, or {} when it scores none."""
    ev = subprocess.run([insd_eval, "--truth", folder, "--estimate", rec, "--json"], capture_output=True, text=True)
    try:
        scores = json.loads(ev.stdout)
    except json.JSONDecodeError:
        return {}
    return {k: scores[k] for k in POSITION_KEYS if scores.get(k) is not None}


def run_set(root, work, insd, vqf_tool, config_text, run_insd, prefix):
    rows = []
    for name in sorted(os.listdir(root)):
        folder = os.path.abspath(os.path.join(root, name))
        if not os.path.exists(os.path.join(folder, "dataset.toml")):
            continue
        truth, moving = read_quats(os.path.join(folder, "state_groundtruth_estimate0", "data.csv"), 4, True)
        row = {"scenario": name}
        rec = os.path.join(work, f"{prefix}_{name}_ekf")
        with open(rec + ".toml", "w") as f:
            f.write(config_text(folder, "ekf", rec))
        rc, _ = run_insd(insd, rec + ".toml", rec + ".log")
        row["ekf"] = score(read_quats(os.path.join(rec, "nav0", "data.csv"), 4), truth, moving) if rc == 0 else None
        if row["ekf"] is not None:
            row["ekf"].update(positions(os.path.join(os.path.dirname(insd), "insd-eval"), folder, rec))
        if rc != 0:
            row["ekf_error"] = f"insd exit {rc} (see {rec}.log)"
        row["vqf"] = None
        if vqf_tool:
            out = os.path.join(work, f"{prefix}_{name}_vqf.csv")
            if subprocess.run([vqf_tool, folder, out]).returncode == 0:
                row["vqf"] = score(read_quats(out, 1), truth, moving)
        rows.append(row)
    return rows


def fmt(v, decimals=2):
    return "      -" if v is None else f"{v:7.{decimals}f}"


def print_table(title, rows):
    print(f"\n{title}")
    print(f"{'scenario':<22} {'ekf tot':>7} {'head':>7} {'incl':>7} {'w.hold':>7}   {'VQF tot':>7} {'head':>7} "
          f"{'incl':>7} {'w.hold':>7}   {'ekf/VQF':>7}")
    keys = ("total_rmse_deg", "heading_rmse_deg", "inclination_rmse_deg", "worst_hold_deg")
    for r in rows:
        e, v = r["ekf"] or {}, r["vqf"] or {}
        ratio = e["total_rmse_deg"] / v["total_rmse_deg"] if e and v and v["total_rmse_deg"] > 0 else None
        print(f"{r['scenario']:<22} " + " ".join(fmt(e.get(k)) for k in keys) + "   " +
              " ".join(fmt(v.get(k)) for k in keys) + "   " + fmt(ratio) +
              (f"  {r['ekf_error']}" if "ekf_error" in r else ""))


def print_positions(title, rows):
    print(f"\n{title}")
    print(f"{'scenario':<22} {'local':>7} {'of':>7} {'error':>7} {'rest':>7}   {'horiz':>7} {'GPS h':>7} "
          f"{'gap max':>7} {'gap end':>7} {'align':>7}")
    print(f"{'':<22} {'m':>7} {'m':>7} {'m':>7} {'m':>7}   {'m':>7} {'m':>7} {'m':>7} {'m':>7} {'s':>7}")
    for r in rows:
        e = r["ekf"] or {}
        print(f"{r['scenario']:<22} " + " ".join(fmt(e.get(k), 3) for k in POSITION_KEYS[:4]) + "   " +
              " ".join(fmt(e.get(k), 3) for k in POSITION_KEYS[4:]))


def seed_section(seed_root, build, work, config_text, run_insd):
    """Runs and prints the seed table when `seed_root` holds the scenarios; returns its rows."""
    if not os.path.isdir(seed_root):
        return None
    insd = os.path.join(build, "bin", "insd")
    vqf_tool = os.path.join(build, "bin", "insd-vqf")
    if not os.access(vqf_tool, os.X_OK):
        vqf_tool = ""
    result = {}
    for set_name, label in SETS:
        root = os.path.join(seed_root, set_name)
        if os.path.isdir(root):
            result[set_name] = run_set(root, work, insd, vqf_tool, config_text, run_insd, set_name)
    print(f"\nseed-grade scenarios ({seed_root}): attitude RMSE (deg) over every IMU instant after "
          f"{SETTLE_S:g} s, w.hold = the worst rest's mean error")
    for set_name, label in SETS:
        if set_name in result:
            print_table(f"{set_name}/ ({label})", result[set_name])
    print("\npositions of the same ekf runs (insd-eval): local = the local position's displacement from the first "
          "rest to the last, of the truth's, and its error; rest = its largest movement within a rest; horiz = the "
          "absolute position's horizontal RMSE beside the raw GPS's; gap max / end = the largest horizontal error "
          "inside the GNSS outage / at its end; align = first fix -> first position")
    for set_name, label in SETS:
        if set_name in result:
            print_positions(f"{set_name}/ ({label})", result[set_name])
    if not vqf_tool:
        print("(no VQF column: configure with -DINSD_VQF_DIR=<checkout of the official VQF> and build insd-vqf)")
    return result
