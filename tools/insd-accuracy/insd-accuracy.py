#!/usr/bin/env python3
"""insd-accuracy: the accuracy benchmark behind `make accuracy`.

Replays every data set under <data>/broad and <data>/nav with each estimator through the real
service (bin/insd, replay speed "max" -> estimator -> recorder), scores each recording with
bin/insd-eval, and prints one table: data set, estimator, the metrics, and the service's CPU time
per second of data (getrusage of the child: user + system). The BROAD rows end with the mean over
trials beside the published VQF / Madgwick / Mahony figures of <data>/README.md. The table is
also written as JSON (default: <build>/../accuracy.json, i.e. build/accuracy.json).

The nav drives are run a second time with the ekf as a warm start ("ekf warm"): the first run's
state file (its learnt gyro and accelerometer biases, saved on exit) is loaded by the second, as
a restart of the same IMU would load it. The second run is another power-up, not the same one: the
drives' simulated biases are constant, so replaying the same file would hand the filter the very
biases it saved (nearly its truth). The warm run replays a copy of the drive whose IMU biases are
redrawn within the turn-on repeatability the ekf assumes for a saved bias (the
`gyro_bias_warm_rad_s` and `accel_bias_warm_m_s2` defaults of `insd --describe ekf`, 1 sigma per
axis, a fixed pseudo-random draw per data set), as a second power-up of the same IMU would have them.

    insd-accuracy --build build/release [--data DIR] [--estimators ekf,complementary]
                  [--only SUBSTRING] [--json OUT] [--keep] [--check FIGURES.toml] [--seed DIR]
                  [--no-seed | --seed-only]

--seed (default <build>/seed-data, written by the seed_scenarios target) adds the seed table when
that folder exists: the ekf beside the official VQF on the seed-grade robot scenarios, the set
tuned on and the held-out set apart (seed_table.py, copied beside this script). --no-seed leaves
it out; --seed-only runs nothing else (make test checks each part on its own).

--check holds the table to the README's headline figures (tests/accuracy/headline.toml for the
shared data, uav_headline.toml for the UAV flights, seed_headline.toml for the seed table's
`dataset = "seed-heldout/<scenario>"` rows; all three run by `make test`): each listed figure must be within its bound, its bound within 15 % of the figure the
README prints (a guard that guards), and the measurement still that figure (within 5 %), so the
README, the bounds and the measurement cannot drift apart.
"""

import argparse
import json
import os
import random
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib

import insd_seed_table

DEFAULT_DATA = "@INSD_SHARED_DATA_DIR@"
DEFAULT_ESTIMATORS = "ekf,complementary"
# Published figures are BROAD's (README.md table): total, heading, inclination of VQF 9D, and the
# total RMSE of Madgwick and Mahony.
README_ROW = re.compile(r"^\|\s*(\*\*mean\*\*|\d\d_\S+)\s*\|(.*)\|\s*$")


def published_broad(data_dir):
    """{trial or 'mean': {vqf_total, vqf_heading, vqf_inclination, madgwick_total, mahony_total}}"""
    out = {}
    try:
        with open(os.path.join(data_dir, "README.md"), encoding="utf-8") as f:
            for line in f:
                m = README_ROW.match(line.strip())
                if not m:
                    continue
                cells = [c.strip().strip("*") for c in m.group(2).split("|")]
                if len(cells) < 5:
                    continue
                try:
                    vals = [float(c) for c in cells[:5]]
                except ValueError:
                    continue
                key = "mean" if "mean" in m.group(1) else m.group(1)
                out[key] = dict(zip(["vqf_total", "vqf_heading", "vqf_inclination", "madgwick_total",
                                     "mahony_total"], vals))
    except OSError:
        pass
    return out


def data_seconds(folder):
    """Duration of imu0/data.csv from its first and last timestamps (the file's ends only)."""
    path = os.path.join(folder, "imu0", "data.csv")
    with open(path, "rb") as f:
        first = None
        for line in f:
            if line.strip() and not line.startswith(b"#"):
                first = int(line.split(b",")[0])
                break
        f.seek(0, os.SEEK_END)
        f.seek(max(0, f.tell() - 4096))
        lines = [l for l in f.read().splitlines() if l.strip() and not l.startswith(b"#")]
        last = int(lines[-1].split(b",")[0])
    return (last - first) * 1e-9


def describe_default(insd, plugin, key):
    """The declared default of one option, from `insd --describe PLUGIN` (one source of truth)."""
    out = subprocess.run([insd, "--describe", plugin], capture_output=True, text=True).stdout
    for line in out.splitlines():
        cells = line.split()
        if cells and cells[0] == key:
            for c in cells[1:]:
                try:
                    return float(c)
                except ValueError:
                    continue
    sys.exit(f"insd-accuracy: `insd --describe {plugin}` lists no default for {key}")


def second_power_up(folder, out_dir, gyro_sigma_rad_s, accel_sigma_m_s2):
    """A copy of a drive as a second power-up of the same IMU: every IMU sample gets one constant
    bias change per axis, drawn within the turn-on repeatability (its random seed is the data set's name, so
    the table is reproducible). The other streams and the truth are the same files (links)."""
    rng = random.Random(os.path.basename(folder))
    d_gyro = [rng.gauss(0.0, gyro_sigma_rad_s) for _ in range(3)]
    d_accel = [rng.gauss(0.0, accel_sigma_m_s2) for _ in range(3)]
    os.makedirs(os.path.join(out_dir, "imu0"), exist_ok=True)
    for entry in os.listdir(folder):
        if entry != "imu0":
            os.symlink(os.path.join(folder, entry), os.path.join(out_dir, entry))
    with open(os.path.join(folder, "imu0", "data.csv")) as src, \
         open(os.path.join(out_dir, "imu0", "data.csv"), "w") as dst:
        for line in src:
            if line.startswith("#") or not line.strip():
                dst.write(line)
                continue
            c = line.rstrip("\n").split(",")
            v = [float(x) for x in c[1:7]]
            v = [v[i] + d_gyro[i] for i in range(3)] + [v[3 + i] + d_accel[i] for i in range(3)]
            dst.write(c[0] + "," + ",".join(f"{x:.9g}" for x in v) + "\n")
    return d_gyro, d_accel


# A bound may sit at most this far above the figure the README prints.
MAX_BOUND_MARGIN = 0.15
# A bound may sit this much above a figure near zero (a rest that moves 0.000 m): the same slack the
# README-digit check below allows, so a figure of 0 is not held to exactly 0.
MIN_BOUND_SLACK = 0.005


def seed_row(seed, dataset, estimator):
    """The seed table's scores of `estimator` ("ekf" or "vqf") on `dataset` ("<set>/<scenario>")."""
    set_name, _, scenario = dataset.partition("/")
    for r in (seed or {}).get(set_name, []):
        if r["scenario"] == scenario:
            return r.get(estimator) or {"error": r.get(f"{estimator}_error", "not run")}
    return None


def check_figures(path, rows, means, seed=None):
    """Problems (strings) of the measured table against the headline figures in `path`: each
    figure's `measured` is what the README prints (rounded there), `bound` what the test allows."""
    with open(path, "rb") as f:
        figures = tomllib.load(f).get("figure", [])
    if not figures:
        return [f"{path}: no [[figure]] entries"]
    problems = []
    for fig in figures:
        name = f"{fig['dataset']} {fig['estimator']} {fig['metric']}"
        recorded, bound = float(fig["measured"]), float(fig["bound"])
        value = measured_value(fig, rows, means, seed)
        if value is None:
            problems.append(f"{name}: not measured")
            continue
        if bound > max(recorded * (1 + MAX_BOUND_MARGIN), recorded + MIN_BOUND_SLACK) + 1e-9:
            problems.append(f"{name}: bound {bound} is more than {MAX_BOUND_MARGIN:.0%} above the figure {recorded}")
        if value > bound:
            problems.append(f"{name}: measured {value:.4f} exceeds its bound {bound} (README {recorded})")
        elif abs(value - recorded) > max(0.005, 0.05 * recorded):
            problems.append(f"{name}: measured {value:.4f}, but the README's figure is {recorded}: "
                            f"update README.md and {os.path.basename(path)} together")
        else:
            print(f"  ok  {name}: {value:.4f} (README {recorded}, bound {bound})")
    return problems


def measured_value(fig, rows, means, seed):
    """The table's value for one headline figure, or None when it was not measured."""
    if fig["dataset"] == "broad/mean":
        row = next((m for m in means if m["estimator"] == fig["estimator"]), None)
    elif fig["dataset"].startswith("seed"):
        row = seed_row(seed, fig["dataset"], fig["estimator"])
    else:
        row = next((r for r in rows if r["dataset"] == fig["dataset"] and r["estimator"] == fig["estimator"]), None)
    if row is None or "error" in row:
        return None
    return row.get(fig["metric"])


def update_figures(path, rows, means, seed, margin=0.12):
    """Rewrites `measured` (and `bound`, `margin` above it) of every figure in `path` from this
    table, keeping the file's comments and order: for a change that moves figures on purpose; the
    README's digits are then updated by hand from the same run. Returns the figures not measured."""
    with open(path, "rb") as f:
        figures = tomllib.load(f).get("figure", [])
    with open(path) as f:
        blocks = f.read().split("[[figure]]")
    missing = []
    for i, fig in enumerate(figures, start=1):
        value = measured_value(fig, rows, means, seed)
        if value is None:
            missing.append(f"{fig['dataset']} {fig['estimator']} {fig['metric']}")
            continue
        block = re.sub(r"(?m)^measured = .*$", f"measured = {value:.4f}", blocks[i])
        bound = max(value * (1 + margin), value + MIN_BOUND_SLACK)
        blocks[i] = re.sub(r"(?m)^bound = .*$", f"bound = {bound:.4f}", block)
    with open(path, "w") as f:
        f.write("[[figure]]".join(blocks))
    return missing


def config_text(dataset, estimator, recording, state_file=""):
    state = f'state_file = "{state_file}"\n' if state_file else ""
    return f"""# generated by insd-accuracy
[runtime]
rate_hz = 100
lock_memory = false
mode = "lockstep"
{state}
[[source]]
plugin = "replay"
path = "{dataset}"
speed = "max"

[estimator]
primary = "{estimator}"

[[sink]]
plugin = "recorder"
path = "{recording}"
raw = false
"""


def run_insd(insd, config, log_path):
    """Runs insd on config; returns (exit status, CPU seconds of the child)."""
    with open(log_path, "w") as log:
        proc = subprocess.Popen([insd, "--config", config], stdout=log, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(proc.pid, 0)
    proc.returncode = os.waitstatus_to_exitcode(status)
    return proc.returncode, usage.ru_utime + usage.ru_stime


def fmt(v, width=7, decimals=2):
    if v is None:
        return "-".rjust(width)
    return f"{v:{width}.{decimals}f}"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True, help="build folder with bin/insd, bin/insd-eval, lib/insd/plugins")
    ap.add_argument("--data", default=os.environ.get("INSD_DATA_DIR", DEFAULT_DATA))
    ap.add_argument("--estimators", default=DEFAULT_ESTIMATORS)
    ap.add_argument("--only", default="", help="only data sets whose name contains this")
    ap.add_argument("--json", default="", help="where to write the table as JSON")
    ap.add_argument("--keep", action="store_true", help="keep the recordings and logs")
    ap.add_argument("--check", default="", help="headline figures (TOML) the table must hold")
    ap.add_argument("--update", default="", help="headline figures (TOML) to rewrite from this table "
                    "(measured, and bound 12 %% or 0.005 above), for a change that moves them on purpose")
    ap.add_argument("--seed", default="", help="seed-grade scenarios (default <build>/seed-data)")
    parts = ap.add_mutually_exclusive_group()
    parts.add_argument("--no-seed", action="store_true", help="leave the seed table out")
    parts.add_argument("--seed-only", action="store_true", help="only the seed table")
    args = ap.parse_args()

    build = os.path.abspath(args.build)
    insd = os.path.join(build, "bin", "insd")
    insd_eval = os.path.join(build, "bin", "insd-eval")
    plugins = os.path.join(build, "lib", "insd", "plugins")
    json_out = args.json or os.path.join(os.path.dirname(build), "accuracy.json")
    for tool in (insd, insd_eval):
        if not os.access(tool, os.X_OK):
            sys.exit(f"insd-accuracy: {tool} is missing: build it first (make release)")
    for p in ("replay", "recorder"):
        if not os.path.exists(os.path.join(plugins, f"libinsd_{p}.so")):
            sys.exit(f"insd-accuracy: plugin {p} not found in {plugins}")

    estimators, skipped = [], []
    for e in [x.strip() for x in args.estimators.split(",") if x.strip()]:
        if os.path.exists(os.path.join(plugins, f"libinsd_{e}.so")):
            estimators.append(e)
        else:
            skipped.append(e)
            print(f"insd-accuracy: estimator '{e}' skipped: no {plugins}/libinsd_{e}.so yet")
    datasets = []
    for group in () if args.seed_only else ("broad", "nav"):
        root = os.path.join(args.data, group)
        if not os.path.isdir(root):
            print(f"insd-accuracy: no {root}")
            continue
        for name in sorted(os.listdir(root)):
            folder = os.path.abspath(os.path.join(root, name))  # linked to from the work folder
            if os.path.exists(os.path.join(folder, "dataset.toml")) and args.only in f"{group}/{name}":
                datasets.append((group, name, folder))

    work = tempfile.mkdtemp(prefix="insd-accuracy-")
    env = dict(os.environ, INSD_PLUGIN_PATH=plugins)
    os.environ.update(env)
    published = published_broad(args.data)
    rows, failures = [], 0
    repeatability = None
    for group, name, folder in datasets:
        seconds = data_seconds(folder)
        runs = [(est, "") for est in estimators]
        replayed = folder
        if group == "nav" and "ekf" in estimators:
            runs.append(("ekf", "warm"))  # after the cold ekf run, which saved the state file
            # The state file is bound to its IMU source (the replay's path, as a device's), so
            # every run of this drive replays one path: the drive itself, then its second power-up.
            replayed = os.path.join(work, f"{group}_{name}_imu")
            os.symlink(folder, replayed)
        for est, variant in runs:
            tag = f"{group}_{name}_{est}"
            rec = os.path.join(work, tag + ("_" + variant if variant else ""))
            cfg = rec + ".toml"
            log = rec + ".log"
            state = os.path.join(work, tag + ".state") if group == "nav" and est == "ekf" else ""
            power_up = None
            if variant == "warm":
                if repeatability is None:
                    repeatability = (describe_default(insd, "ekf", "gyro_bias_warm_rad_s"),
                                     describe_default(insd, "ekf", "accel_bias_warm_m_s2"))
                os.remove(replayed)  # the link to the drive: the same IMU, powered up again
                d_gyro, d_accel = second_power_up(folder, replayed, *repeatability)
                power_up = {"gyro_bias_change_rad_s": d_gyro, "accel_bias_change_m_s2": d_accel}
            with open(cfg, "w") as f:
                f.write(config_text(replayed, est, rec, state))
            rc, cpu_s = run_insd(insd, cfg, log)
            label = f"{est} {variant}" if variant else est
            row = {"dataset": f"{group}/{name}", "group": group, "estimator": label, "data_s": round(seconds, 3),
                   "cpu_s": round(cpu_s, 3), "cpu_per_data_s": round(cpu_s / seconds, 5) if seconds > 0 else None}
            if power_up:
                row["second_power_up"] = power_up
            warm_but_cold = False
            if variant == "warm" and rc == 0:
                with open(log) as f:
                    warm_but_cold = "starts from its state" not in f.read()
            if warm_but_cold:
                # A cold run under the warm label would be a wrong row, not a worse one.
                row["error"] = f"the warm run did not start from the saved state (see {log})"
                failures += 1
            elif rc != 0:
                with open(log) as f:
                    tail = f.read().strip().splitlines()[-3:]
                row["error"] = f"insd exit {rc}: " + " / ".join(tail)
                failures += 1
            else:
                ev = subprocess.run([insd_eval, "--truth", folder, "--estimate", rec, "--json"],
                                    capture_output=True, text=True)
                try:
                    scores = json.loads(ev.stdout)
                    if "error" in scores:
                        row["error"] = scores["error"]
                        failures += 1
                    else:
                        row.update({k: v for k, v in scores.items() if k not in ("dataset",)})
                except json.JSONDecodeError:
                    row["error"] = f"insd-eval exit {ev.returncode}: {ev.stderr.strip()}"
                    failures += 1
            if group == "broad" and name in published:
                row["published"] = published[name]
            rows.append(row)
            print(f"  {row['dataset']:<46} {label:<14} done ({cpu_s:.1f} s CPU)", flush=True)

    # BROAD means per estimator.
    means = []
    for est in estimators:
        b = [r for r in rows if r["group"] == "broad" and r["estimator"] == est and "error" not in r]
        if not b:
            continue
        mean = lambda k: sum(r[k] for r in b) / len(b)
        means.append({"estimator": est, "trials": len(b), "total_rmse_deg": mean("total_rmse_deg"),
                      "heading_rmse_deg": mean("heading_rmse_deg"),
                      "inclination_rmse_deg": mean("inclination_rmse_deg"),
                      "cpu_per_data_s": mean("cpu_per_data_s"), "published": published.get("mean")})

    # The table.
    print()
    print(f"{'data set':<46} {'estimator':<14} {'total':>7} {'head':>7} {'incl':>7} {'horiz':>7} {'h.max':>7} "
          f"{'vert':>7} {'vel':>7} {'roll':>7} {'pitch':>7} {'yaw':>7} {'NEESa':>7} {'NEESp':>7} {'cpu/s':>8}"
          f"  {'VQF total':>9}")
    print(f"{'':<46} {'':<14} {'deg':>7} {'deg':>7} {'deg':>7} {'m':>7} {'m':>7} {'m':>7} {'m/s':>7} {'deg':>7} "
          f"{'deg':>7} {'deg':>7} {'':>7} {'':>7} {'s/s':>8}")
    for r in rows:
        line = f"{r['dataset']:<46} {r['estimator']:<14} "
        if "error" in r:
            print(line + "FAILED: " + r["error"][:120])
            continue
        g = r.get
        line += " ".join(fmt(g(k)) for k in ("total_rmse_deg", "heading_rmse_deg", "inclination_rmse_deg",
                                             "horizontal_rmse_m", "horizontal_max_m", "vertical_rmse_m",
                                             "velocity_rmse_m_s", "roll_rmse_deg", "pitch_rmse_deg",
                                             "yaw_rmse_deg", "nees_attitude", "nees_position"))
        line += f" {fmt(g('cpu_per_data_s'), 8, 4)}"
        if "published" in r:
            line += f"  {fmt(r['published']['vqf_total'], 9)}"
        print(line)
    # Navigation rows beside the raw GPS they were given: the bar a navigator has to beat.
    nav = [r for r in rows if r["group"] == "nav" and "error" not in r and r.get("gnss_horizontal_rmse_m") is not None]
    if nav:
        print()
        print(f"{'navigation vs its raw GPS':<46} {'estimator':<14} {'GPS h':>7} {'GPS v':>7} {'horiz':>7} "
              f"{'vert':>7} {'h.a.t.':>7} {'gap end':>7}")
        print(f"{'':<46} {'':<14} {'m':>7} {'m':>7} {'m':>7} {'m':>7} {'m':>7} {'m':>7}")
        for r in nav:
            g = r.get
            print(f"{r['dataset']:<46} {r['estimator']:<14} " +
                  " ".join(fmt(g(k)) for k in ("gnss_horizontal_rmse_m", "gnss_vertical_rmse_m", "horizontal_rmse_m",
                                               "vertical_rmse_m", "height_above_takeoff_rmse_m",
                                               "gnss_gap_end_max_m")))
        print("(GPS h/v: the receiver's own RMSE over its fixes; h.a.t.: height above take-off RMSE; "
              "gap end: the largest horizontal error at the end of a GNSS gap; n/a: not published or no gap)")
    if means:
        print()
        print(f"BROAD mean over trials{'':<24} {'':<14} {'total':>7} {'head':>7} {'incl':>7}")
        for m in means:
            print(f"{'  insd ' + m['estimator'] + ' (' + str(m['trials']) + ' trials)':<61} "
                  f"{fmt(m['total_rmse_deg'])} {fmt(m['heading_rmse_deg'])} {fmt(m['inclination_rmse_deg'])}")
        p = published.get("mean")
        if p:
            print(f"{'  published VQF 9D (BROAD README)':<61} {fmt(p['vqf_total'])} {fmt(p['vqf_heading'])} "
                  f"{fmt(p['vqf_inclination'])}")
            print(f"{'  published Madgwick (best single parameter set)':<61} {fmt(p['madgwick_total'])}")
            print(f"{'  published Mahony (best single parameter set)':<61} {fmt(p['mahony_total'])}")
    if repeatability:
        print(f"\n'ekf warm': a second power-up from the first run's state file, IMU biases redrawn "
              f"(1 sigma {repeatability[0]} rad/s gyro, {repeatability[1]} m/s^2 accelerometer per axis)")
    if skipped:
        print(f"\nskipped estimators (plugin not built): {', '.join(skipped)}")

    seed = insd_seed_table.seed_section(args.seed or os.path.join(build, "seed-data"), build, work,
                                        config_text, run_insd) if "ekf" in estimators and not args.no_seed else None
    if args.seed_only and seed is None:
        sys.exit(f"insd-accuracy: no seed-grade scenarios in {args.seed or os.path.join(build, 'seed-data')}: "
                 "build the seed_scenarios target")

    with open(json_out, "w") as f:
        json.dump({"data": args.data, "estimators": estimators, "skipped_estimators": skipped, "rows": rows,
                   "broad_mean": means, "published_broad": published, "seed": seed}, f, indent=2)
    print(f"\nwritten: {json_out}")
    if args.keep:
        print(f"recordings and logs kept in {work}")
    else:
        shutil.rmtree(work, ignore_errors=True)
    if args.update:
        missing = update_figures(args.update, rows, means, seed)
        print(f"\nupdated {args.update}" + (f"; not measured, left as they were: {', '.join(missing)}" if missing else ""))
    if args.check:
        print(f"\nheadline figures ({args.check}):")
        problems = check_figures(args.check, rows, means, seed)
        for p in problems:
            print(f"  FAIL {p}")
        if problems:
            return 1
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
