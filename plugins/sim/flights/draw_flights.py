#!/usr/bin/env python3
"""Draws fresh multirotor flights: a trajectory from the committed flight definitions, the physics
drawn at random from the seed, so a figure can be measured on flights nobody has tuned on.

    plugins/sim/flights/draw_flights.py --build build/release --out /tmp/draws --seeds 1101-1108
    build/release/bin/insd-accuracy --build build/release --no-seed --estimators ekf --data /tmp/draws

Each seed picks a template (plugins/sim/flights/uav_*.toml, tests/ins/flights/uav_heldout_*.toml,
in turn) for its trajectory and outage, then redraws what the issue's independent
simulator varies (issue 17, item 5), uniformly within these ranges:
  site            one of SITES below (both hemispheres, dips from -64 to +65 deg)
  heading         initial heading -180..180 deg
  drag            0.2..0.6 1/s; wind 0..5 m/s from any direction, gusts 0.2 + 0.1..0.35 x wind
  motor field     -6..6 uT per body axis at hover thrust (z -8..8)
  vibration       0.5..2 x the template's (accelerometer and gyro), rotor 100..200 Hz at hover
  IMU grade       gyro noise 0.7..2 x, bias 0.2..1.0 deg/s, scale 0.5..2 %; accelerometer noise
                  0.7..2 x, bias 5..30 mg, scale 0.2..1 %
  receiver        wander 0.8..2.0 m horizontal (vertical 1.5..2.5 x), correlation 30..120 s
  barometer       weather 30..200 Pa/h, rotor-wash coefficients 0..-0.12 (body x, y)
The drawn values are written to OUT/draws.txt. A draw is fresh once: after a figure from it has
been looked at to decide anything, it is tuning data (say so beside the figure).
"""
import argparse
import glob
import math
import os
import random
import re
import subprocess
import sys

# name: (lat deg, lon deg, ellipsoidal alt m, geoid separation m, field NED uT (WMM-class values))
SITES = {
    "zurich": (47.408, 8.508, 548.0, 48.0, (21.4, 1.2, 43.3)),
    "madrid": (40.453, -3.726, 700.0, 52.0, (25.8, 0.4, 37.0)),
    "denver": (39.740, -104.990, 1600.0, -17.0, (20.1, 2.7, 48.0)),
    "sydney": (-33.870, 151.210, 60.0, 22.0, (24.0, 5.4, -51.5)),
    "singapore": (1.300, 103.800, 20.0, 8.0, (40.5, 0.2, -12.0)),
}


def toml_value(v):
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(round(v, 6))
    return str(v)


def set_key(text, key, value):
    """Sets `key = value` in the source table (the first table of every flight definition)."""
    line = f"{key} = {toml_value(value)}"
    pattern = re.compile(rf"^{re.escape(key)}\s*=.*$", re.M)
    if pattern.search(text):
        return pattern.sub(line, text, count=1)
    return re.sub(r"^(random_seed\s*=.*)$", lambda m: m.group(1) + "\n" + line, text, count=1, flags=re.M)


def get_number(text, key, default=None):
    m = re.search(rf"^{re.escape(key)}\s*=\s*([-0-9.eE+]+)", text, re.M)
    return float(m.group(1)) if m else default


def get_vector(text, key):
    m = re.search(rf"^{re.escape(key)}\s*=\s*\[([^\]]*)\]", text, re.M)
    return [float(x) for x in m.group(1).split(",")] if m else None


def draw(template_text, seed):
    r = random.Random(seed)
    u = r.uniform
    t = set_key(template_text, "random_seed", seed)
    drawn = {}

    def put(key, value):
        nonlocal t
        t = set_key(t, key, value)
        drawn[key] = value

    site = r.choice(sorted(SITES))
    lat, lon, alt, geoid, field = SITES[site]
    drawn["site"] = site
    put("origin_lat_deg", lat)
    put("origin_lon_deg", lon)
    put("origin_alt_m", alt)
    put("geoid_separation_m", geoid)
    put("mag_field_ned_uT", list(field))
    put("initial_heading_deg", u(-180.0, 180.0))
    put("drag_coefficient_1_s", u(0.2, 0.6))
    speed, towards = u(0.0, 5.0), u(0.0, 2.0 * math.pi)
    put("wind_ned_m_s", [speed * math.cos(towards), speed * math.sin(towards), 0.0])
    gust = 0.2 + u(0.1, 0.35) * speed
    put("gust_sigma_m_s", [gust, gust, 0.3 * gust])
    put("motor_field_uT", [u(-6.0, 6.0), u(-6.0, 6.0), u(-8.0, 8.0)])
    vib = u(0.5, 2.0)
    for key in ("vibration_accel_rms_m_s2", "vibration_gyro_rms_deg_s"):
        v = get_vector(t, key)
        if v:
            put(key, [vib * x for x in v])
    for key in ("vibration_accel_noise_m_s2", "vibration_gyro_noise_deg_s"):
        v = get_number(t, key)
        if v is not None:
            put(key, vib * v)
    put("rotor_hz_hover", u(100.0, 200.0))
    put("gyro_noise_density_deg_s_rthz", get_number(t, "gyro_noise_density_deg_s_rthz", 0.01) * u(0.7, 2.0))
    put("gyro_bias_sigma_deg_s", u(0.2, 1.0))
    put("gyro_scale_sigma", u(0.005, 0.02))
    put("accel_noise_density_ug_rthz", get_number(t, "accel_noise_density_ug_rthz", 300.0) * u(0.7, 2.0))
    put("accel_bias_sigma_mg", u(5.0, 30.0))
    put("accel_scale_sigma", u(0.002, 0.01))
    wander = u(0.8, 2.0)
    put("gps_pos_noise_m", wander)
    put("gps_alt_noise_m", wander * u(1.5, 2.5))
    put("gps_pos_corr_time_s", u(30.0, 120.0))
    put("baro_weather_sigma_pa_h", u(30.0, 200.0))
    put("baro_wash_coef", [-u(0.0, 0.12), -u(0.0, 0.12), 0.0])
    return t, drawn


def seeds_of(spec):
    out = []
    for part in spec.split(","):
        a, _, b = part.partition("-")
        out.extend(range(int(a), int(b or a) + 1))
    return out


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    repo = os.path.dirname(os.path.dirname(os.path.dirname(here)))
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", required=True, help="build folder with bin/insd and lib/insd/plugins")
    ap.add_argument("--out", required=True, help="data folder to write (OUT/nav/NAME per flight)")
    ap.add_argument("--seeds", required=True, help="seeds, e.g. 1101-1108 or 5,9,12")
    args = ap.parse_args()
    templates = sorted(glob.glob(os.path.join(here, "uav_*.toml"))) + sorted(
        glob.glob(os.path.join(repo, "tests", "ins", "flights", "uav_heldout_*.toml")))
    if not templates:
        sys.exit("draw_flights: no flight definitions found")
    build = os.path.abspath(args.build)
    out = os.path.abspath(args.out)
    os.makedirs(os.path.join(out, "flights"), exist_ok=True)
    summary = []
    for i, seed in enumerate(seeds_of(args.seeds)):
        template = templates[i % len(templates)]
        with open(template) as f:
            text, drawn = draw(f.read(), seed)
        name = f"draw_{seed}_{os.path.splitext(os.path.basename(template))[0]}"
        definition = os.path.join(out, "flights", name + ".toml")
        with open(definition, "w") as f:
            f.write(f"# Drawn by plugins/sim/flights/draw_flights.py from {os.path.relpath(template, repo)}, seed {seed}\n")
            f.write(text)
        cmd = ["cmake", f"-DINSD={build}/bin/insd", f"-DPLUGINS={build}/lib/insd/plugins",
               f"-DCONFIG={definition}", f"-DOUT={out}/nav/{name}", "-DGNSS_LATENCY_S=0",
               "-P", os.path.join(here, "record_flight.cmake")]
        rc = subprocess.run(cmd, capture_output=True, text=True)
        if rc.returncode != 0:
            sys.exit(f"draw_flights: recording {name} failed:\n{rc.stdout}{rc.stderr}")
        line = name + ": " + ", ".join(f"{k} {toml_value(v)}" for k, v in drawn.items())
        summary.append(line)
        print(line, flush=True)
    with open(os.path.join(out, "draws.txt"), "w") as f:
        f.write("\n".join(summary) + "\n")
    print(f"{len(summary)} flights in {out}/nav; score them with\n  {build}/bin/insd-accuracy --build {build} "
          f"--no-seed --estimators ekf --data {out}")


if __name__ == "__main__":
    main()
