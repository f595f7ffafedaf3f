// Foxglove's own client (@foxglove/ws-protocol, pinned in package-lock.json) against a running
// insd. Two steps, run by tests/web/web_test.cpp:
//   node foxglove_client.mjs collect WS_URL OUT.json SECONDS
//     connect, check serverInfo and the advertised channels (encoding, schema parses), subscribe
//     to every channel, decode each message with its channel's schema, unsubscribe /imu and check
//     it stops; write what was received to OUT.json
//   node foxglove_client.mjs check OUT.json RECORDING_DIR
//     after insd has exited: every value received must be what the recorder wrote in the same run
import foxglove from "@foxglove/ws-protocol";
import WebSocket from "ws";

const { FoxgloveClient } = foxglove;
import fs from "node:fs";
import path from "node:path";
import { schemaMismatch, readCsv, num, close, fail, readJson, writeJson, sleep } from "./common.mjs";

const EXPECTED = {
  "/imu": "insd.Imu", "/mag": "insd.Mag", "/gnss": "foxglove.LocationFix", "/gnss/status": "insd.GnssStatus",
  "/nav": "insd.NavState", "/nav/location": "foxglove.LocationFix", "/tf": "foxglove.FrameTransform",
  "/diagnostics": "insd.Diagnostics", "/health": "insd.Health",
};

async function collect(url, out, seconds) {
  const client = new FoxgloveClient({ ws: new WebSocket(url, [FoxgloveClient.SUPPORTED_SUBPROTOCOL]) });
  const result = { serverInfo: null, channels: [], messages: {}, afterUnsubscribe: 0, statuses: [] };
  const channels = new Map();  // channel id -> {topic, schema}
  const subs = new Map();      // subscription id -> topic
  let imuSub = null, imuUnsubscribed = false;
  const decoder = new TextDecoder();
  const closed = new Promise((resolve) => client.on("close", resolve));
  client.on("error", (e) => fail(`client error: ${e.message ?? e}`));
  client.on("serverInfo", (info) => { result.serverInfo = info; });
  client.on("status", (s) => result.statuses.push(s));
  client.on("advertise", (list) => {
    for (const ch of list) {
      if (ch.encoding !== "json" || ch.schemaEncoding !== "jsonschema") fail(`${ch.topic}: encoding ${ch.encoding}/${ch.schemaEncoding}`);
      const schema = JSON.parse(ch.schema);
      channels.set(ch.id, { topic: ch.topic, schema });
      result.channels.push({ id: ch.id, topic: ch.topic, schemaName: ch.schemaName });
      const id = client.subscribe(ch.id);
      subs.set(id, ch.topic);
      if (ch.topic === "/imu") imuSub = id;
    }
  });
  client.on("message", ({ subscriptionId, timestamp, data }) => {
    const topic = subs.get(subscriptionId);
    if (topic === undefined) fail(`message for unknown subscription ${subscriptionId}`);
    if (topic === "/imu" && imuUnsubscribed) { result.afterUnsubscribe++; return; }
    const msg = JSON.parse(decoder.decode(data));
    const ch = [...channels.values()].find((c) => c.topic === topic);
    const mismatch = schemaMismatch(ch.schema, msg, topic);
    if (mismatch) fail(`message does not match its schema: ${mismatch}`);
    (result.messages[topic] ??= []).push({ t: timestamp.toString(), msg });
  });
  await sleep(seconds * 1000);
  client.unsubscribe(imuSub);
  await sleep(300);  // messages already on the wire may still arrive
  imuUnsubscribed = true;
  await sleep(700);
  client.close();
  await closed;
  writeJson(out, result);
  const counts = Object.fromEntries(Object.entries(result.messages).map(([k, v]) => [k, v.length]));
  console.log(`collected: ${JSON.stringify(counts)}; /imu after unsubscribe: ${result.afterUnsubscribe}`);
}

// Reads gnss0/nmea.log ("t_ns,$GPGGA,..." lines): t_ns -> [lat, lon] (degrees) of each GGA.
function readGga(file) {
  const out = new Map();
  for (const line of fs.readFileSync(file, "utf8").split("\n")) {
    const f = line.split("*")[0].split(",");
    if (!f[1] || !f[1].endsWith("GGA") || !f[3]) continue;
    const angle = (s, deg, hemi) => (Number(s.slice(0, deg)) + Number(s.slice(deg)) / 60) * (hemi === "S" || hemi === "W" ? -1 : 1);
    out.set(f[0], [angle(f[3], 2, f[4]), angle(f[5], 3, f[6])]);
  }
  return out;
}

function check(file, rec) {
  const r = readJson(file);
  if (!r.serverInfo || r.serverInfo.name !== "insd") fail("no serverInfo from insd");
  for (const [topic, schemaName] of Object.entries(EXPECTED)) {
    const ch = r.channels.find((c) => c.topic === topic);
    if (!ch) fail(`channel ${topic} not advertised`);
    if (ch.schemaName !== schemaName) fail(`${topic}: schema ${ch.schemaName}, expected ${schemaName}`);
  }
  // 3 s at 100 Hz (IMU, mag, nav), 5 Hz (GNSS), 1 Hz (diagnostics): a third of it at least, on a loaded machine.
  const need = { "/imu": 70, "/mag": 100, "/nav": 100, "/nav/location": 100, "/tf": 100, "/gnss": 5, "/gnss/status": 5, "/diagnostics": 1, "/health": 1 };
  for (const [topic, n] of Object.entries(need)) {
    const got = (r.messages[topic] ?? []).length;
    if (got < n) fail(`${topic}: ${got} messages, expected at least ${n} in the run`);
  }
  if (r.afterUnsubscribe !== 0) fail(`${r.afterUnsubscribe} /imu messages after unsubscribing`);

  const nav = readCsv(path.join(rec, "nav0", "data.csv"));
  const DEG = 180 / Math.PI;
  let compared = 0;
  for (const { t, msg: m } of r.messages["/nav"]) {
    const row = nav.get(t);
    if (!row) fail(`/nav at ${t} is not in the recording`);
    if (String(m.t_ns) !== t) fail(`/nav t_ns ${m.t_ns} != frame timestamp ${t}`);
    const pairs = [
      [m.p_ned_m.n, row.p_RS_R_x], [m.p_ned_m.e, row.p_RS_R_y], [m.p_ned_m.d, row.p_RS_R_z],
      [m.q_nb.w, row.q_RS_w], [m.q_nb.x, row.q_RS_x], [m.q_nb.y, row.q_RS_y], [m.q_nb.z, row.q_RS_z],
      [m.v_ned_m_s.n, row.v_RS_R_x], [m.v_ned_m_s.e, row.v_RS_R_y], [m.v_ned_m_s.d, row.v_RS_R_z],
      [m.lat_deg, row.lat], [m.lon_deg, row.lon], [m.alt_m, row.alt],
      [m.roll_rad * DEG, row.roll], [m.pitch_rad * DEG, row.pitch], [m.yaw_rad * DEG, row.yaw],
      [m.gyro_bias_rad_s.x, row.b_w_x], [m.accel_bias_m_s2.z, row.b_a_z],
      [m.att_var_rad2.n, row.var_att_n], [m.vel_var_m2_s2.e, row.var_v_e], [m.pos_var_m2.d, row.var_p_d],
    ];
    for (const [i, [a, b]] of pairs.entries()) if (!close(a, num(b))) fail(`/nav at ${t}: value ${i} is ${a}, recorded ${b}`);
    if (m.estimator !== row.estimator) fail(`/nav at ${t}: estimator ${m.estimator}, recorded ${row.estimator}`);
    if (m.health !== parseInt(row.health, 16)) fail(`/nav at ${t}: health ${m.health}, recorded ${row.health}`);
    if (m.active !== Number(row.active) || m.failovers !== Number(row.failovers)) fail(`/nav at ${t}: active/failovers differ`);
    ++compared;
  }
  const navByT = new Map(r.messages["/nav"].map(({ t, msg }) => [t, msg]));
  for (const { t, msg: f } of r.messages["/tf"]) {
    const m = navByT.get(t);
    if (!m) continue;
    // The body's forward axis (FLU x = FRD x) in ENU from /tf must be NED forward from /nav, swapped.
    const { w, x, y, z } = f.rotation;
    const fwdEnu = [1 - 2 * (y * y + z * z), 2 * (x * y + w * z), 2 * (x * z - w * y)];
    const q = m.q_nb;
    const fwdNed = [1 - 2 * (q.y * q.y + q.z * q.z), 2 * (q.x * q.y + q.w * q.z), 2 * (q.x * q.z - q.w * q.y)];
    const want = [fwdNed[1], fwdNed[0], -fwdNed[2]];
    for (let i = 0; i < 3; ++i) if (Math.abs(fwdEnu[i] - want[i]) > 1e-9) fail(`/tf at ${t}: forward axis ${fwdEnu} != ${want}`);
    // Before the estimate has a position the body sits at the origin.
    const p = m.p_ned_m.n === null ? { n: 0, e: 0, d: 0 } : m.p_ned_m;
    if (!close(f.translation.x, p.e) || !close(f.translation.y, p.n) || !close(f.translation.z, -p.d))
      fail(`/tf at ${t}: translation is not the ENU position`);
    if (f.parent_frame_id !== "world" || f.child_frame_id !== "base_link") fail("/tf frames");
  }
  for (const { t, msg: l } of r.messages["/nav/location"]) {
    const m = navByT.get(t);
    if (m && (!close(l.latitude, m.lat_deg) || !close(l.longitude, m.lon_deg))) fail(`/nav/location at ${t} != /nav`);
  }

  const imu = readCsv(path.join(rec, "imu0", "data.csv"));
  for (const { t, msg: s } of r.messages["/imu"]) {
    const row = imu.get(t);
    if (!row) fail(`/imu at ${t} is not in the recording`);
    const pairs = [[s.angular_velocity_rad_s.x, row.w_RS_S_x], [s.angular_velocity_rad_s.y, row.w_RS_S_y], [s.angular_velocity_rad_s.z, row.w_RS_S_z],
      [s.linear_acceleration_m_s2.x, row.a_RS_S_x], [s.linear_acceleration_m_s2.y, row.a_RS_S_y], [s.linear_acceleration_m_s2.z, row.a_RS_S_z]];
    for (const [a, b] of pairs) if (a !== num(b)) fail(`/imu at ${t}: ${a} recorded ${b}`);
  }
  const mag = readCsv(path.join(rec, "mag0", "data.csv"));
  for (const { t, msg: s } of r.messages["/mag"]) {
    const row = mag.get(t);
    if (!row) fail(`/mag at ${t} is not in the recording`);
    if (s.magnetic_field_uT.x !== num(row.m_x) || s.magnetic_field_uT.y !== num(row.m_y) || s.magnetic_field_uT.z !== num(row.m_z))
      fail(`/mag at ${t} differs from the recording`);
  }
  const gga = readGga(path.join(rec, "gnss0", "nmea.log"));
  let fixes = 0;
  for (const { t, msg: l } of r.messages["/gnss"]) {
    const rec = gga.get(t);
    if (!rec) fail(`/gnss at ${t} has no GGA in the recording`);
    // GGA keeps 7 decimals of arc minutes: 1.7e-9 degrees.
    if (Math.abs(rec[0] - l.latitude) > 3e-9 || Math.abs(rec[1] - l.longitude) > 3e-9) fail(`/gnss at ${t}: ${l.latitude},${l.longitude} recorded ${rec}`);
    ++fixes;
  }
  for (const { t, msg: s } of r.messages["/gnss/status"]) {
    const rec = gga.get(t);
    if (!rec || Math.abs(rec[0] - s.lat_deg) > 3e-9) fail(`/gnss/status at ${t} differs from the recording`);
  }
  if (fixes < 5) fail(`only ${fixes} GNSS fixes compared`);
  const diag = readCsv(path.join(rec, "diagnostics0", "data.csv"));
  for (const { t, msg: d } of r.messages["/diagnostics"]) {
    const row = diag.get(t);
    if (!row) fail(`/diagnostics at ${t} is not in the recording`);
    if (d.deadline.cycles !== Number(row.cycles) || d.deadline.misses !== Number(row.misses)) fail(`/diagnostics at ${t}: cycles/misses differ`);
    if (d.deadline.wake_hist.length !== 24 || d.deadline.exec_hist.reduce((a, b) => a + b, 0) <= 0) fail("/diagnostics: histograms empty");
  }
  for (const { msg: h } of r.messages["/health"]) {
    if (h.primary !== "ekf" || h.fallback !== "complementary") fail(`/health names ${h.primary}/${h.fallback}`);
  }
  console.log(`matched the recording: ${compared} nav, ${r.messages["/imu"].length} imu, ${r.messages["/mag"].length} mag, ${fixes} GNSS fixes, ${r.messages["/diagnostics"].length} diagnostics`);
}

const [mode, a, b, c] = process.argv.slice(2);
if (mode === "collect") await collect(a, b, Number(c));
else if (mode === "check") check(a, b);
else fail("usage: foxglove_client.mjs collect URL OUT SECONDS | check OUT RECORDING");
