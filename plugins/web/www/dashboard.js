// insd dashboard: a Foxglove WebSocket (foxglove.websocket.v1) client in plain JavaScript.
// It subscribes to /nav, /gnss, /diagnostics and /health, keeps only the newest message of each,
// and redraws at most 20 times a second (the navigation view: at least 10 Hz as required), so a
// 100 Hz feed never queues work in the browser. When no navigation message arrived for a second
// the header says the data stopped; a lost connection is retried every 2 s.
"use strict";

const SUBPROTOCOL = "foxglove.websocket.v1";
const TOPICS = ["/nav", "/gnss", "/diagnostics", "/health"];
const STALE_S = 1.0;
const RENDER_MS = 50;
const DEG = 180 / Math.PI;
const HEALTH_FLAGS = ["initialising", "accel_rejected", "accel_down_weighted", "mag_rejected", "mag_disturbed",
  "at_rest", "gnss_rejected", "dead_reckoning", "numerical_fault", "covariance_bound", "no_mag"];
const BAD_FLAGS = new Set(["numerical_fault", "covariance_bound", "dead_reckoning"]);
const VALIDITY_FLAGS = ["attitude", "heading", "velocity", "position", "utc_from_gnss"];

const state = {
  nav: null, navT: null, navArrival: 0, gnss: null, diag: null, health: null,
  dirty: false, connected: false,
  renderTimes: [],  // performance.now() of the last redraws of the navigation view (read by the browser test)
  track: [], fixes: [], history: [],  // INS points {n, e, dr}, GNSS fixes {n, e}, {t, speed, h}
};

const $ = (id) => document.getElementById(id);
const fmt = (v, d) => (v === null || v === undefined || !Number.isFinite(v) ? "–" : v.toFixed(d));

// ---- connection -------------------------------------------------------------------------------
function connect() {
  const url = `${location.protocol === "https:" ? "wss" : "ws"}://${location.host}/`;
  $("ws-url").textContent = url;
  const ws = new WebSocket(url, [SUBPROTOCOL]);
  ws.binaryType = "arraybuffer";
  const subs = new Map();  // subscription id -> topic
  ws.onopen = () => { state.connected = true; };
  ws.onclose = () => { state.connected = false; setTimeout(connect, 2000); };
  ws.onmessage = (ev) => {
    if (typeof ev.data === "string") {
      const msg = JSON.parse(ev.data);
      if (msg.op === "advertise") {
        const subscriptions = [];
        for (const ch of msg.channels) {
          if (TOPICS.includes(ch.topic)) {
            const id = subscriptions.length + subs.size;
            subs.set(id, ch.topic);
            subscriptions.push({ id, channelId: ch.id });
          }
        }
        ws.send(JSON.stringify({ op: "subscribe", subscriptions }));
      }
      return;
    }
    const view = new DataView(ev.data);
    if (view.getUint8(0) !== 1) return;  // Message Data only
    const topic = subs.get(view.getUint32(1, true));
    const t = view.getBigUint64(5, true);
    const payload = JSON.parse(new TextDecoder().decode(new Uint8Array(ev.data, 13)));
    onMessage(topic, t, payload);
  };
}

function onMessage(topic, t, m) {
  if (topic === "/nav") {
    state.nav = m; state.navT = t; state.navArrival = performance.now();
    const p = m.p_ned_m;
    if (p && p.n !== null && p.e !== null) {
      const last = state.track[state.track.length - 1];
      const dr = m.health_flags.includes("dead_reckoning");
      if (!last || Math.hypot(p.n - last.n, p.e - last.e) > 0.05 || last.dr !== dr) {
        state.track.push({ n: p.n, e: p.e, dr });
        if (state.track.length > 20000) state.track.splice(0, 5000);
      }
    }
    const s = state.history[state.history.length - 1];
    const tsec = Number(t) / 1e9;
    if (!s || tsec - s.t >= 0.1) {
      const v = m.v_ned_m_s;
      state.history.push({ t: tsec, speed: Math.hypot(v.n ?? NaN, v.e ?? NaN), h: p && p.d !== null ? -p.d : NaN });
      while (state.history.length && tsec - state.history[0].t > 60) state.history.shift();
    }
  } else if (topic === "/gnss") {
    state.gnss = m;
    const o = state.nav && state.nav.origin;
    if (o && o.lat_deg !== null && Number.isFinite(m.latitude)) {
      const ne = localNE(m.latitude, m.longitude, o.lat_deg, o.lon_deg);
      state.fixes.push(ne);
      if (state.fixes.length > 5000) state.fixes.splice(0, 1000);
    }
  } else if (topic === "/diagnostics") {
    state.diag = m;
  } else if (topic === "/health") {
    state.health = m;
  }
  state.dirty = true;
}

// WGS-84 local north/east (metres) of a fix from the navigation origin (flat earth: the track
// spans kilometres at most).
function localNE(lat, lon, lat0, lon0) {
  const a = 6378137.0, e2 = 6.69437999014e-3, s = Math.sin(lat0 / DEG);
  const rn = a / Math.sqrt(1 - e2 * s * s), rm = rn * (1 - e2) / (1 - e2 * s * s);
  return { n: (lat - lat0) / DEG * rm, e: (lon - lon0) / DEG * rn * Math.cos(lat0 / DEG) };
}

// ---- drawing ----------------------------------------------------------------------------------
function drawAttitude(roll, pitch) {
  const c = $("attitude"), g = c.getContext("2d"), w = c.width, h = c.height, r = w / 2 - 6;
  g.clearRect(0, 0, w, h);
  g.save();
  g.beginPath(); g.arc(w / 2, h / 2, r, 0, 2 * Math.PI); g.clip();
  g.translate(w / 2, h / 2); g.rotate(-roll);
  const px = r / 45;  // pixels per degree of pitch
  const off = pitch * DEG * px;
  g.fillStyle = "#2f6fb0"; g.fillRect(-2 * r, -3 * r + off, 4 * r, 3 * r);
  g.fillStyle = "#7a5230"; g.fillRect(-2 * r, off, 4 * r, 3 * r);
  g.strokeStyle = "#fff"; g.lineWidth = 2;
  g.beginPath(); g.moveTo(-2 * r, off); g.lineTo(2 * r, off); g.stroke();
  g.lineWidth = 1; g.font = "10px sans-serif"; g.fillStyle = "#fff";
  for (let d = -40; d <= 40; d += 10) {
    if (d === 0) continue;
    const y = off - d * px, len = d % 20 === 0 ? 40 : 20;
    g.beginPath(); g.moveTo(-len, y); g.lineTo(len, y); g.stroke();
    g.fillText(String(d), len + 4, y + 3);
  }
  g.restore();
  g.strokeStyle = "#ffd33d"; g.lineWidth = 3;
  g.beginPath(); g.moveTo(w / 2 - 60, h / 2); g.lineTo(w / 2 - 20, h / 2); g.lineTo(w / 2 - 10, h / 2 + 10);
  g.moveTo(w / 2 + 60, h / 2); g.lineTo(w / 2 + 20, h / 2); g.lineTo(w / 2 + 10, h / 2 + 10); g.stroke();
  g.beginPath(); g.arc(w / 2, h / 2, r, 0, 2 * Math.PI); g.strokeStyle = "#8a97a5"; g.lineWidth = 2; g.stroke();
}

function drawCompass(yaw) {
  const c = $("compass"), g = c.getContext("2d"), w = c.width, h = c.height, r = w / 2 - 6;
  g.clearRect(0, 0, w, h);
  g.save(); g.translate(w / 2, h / 2); g.rotate(-yaw);
  g.strokeStyle = "#8a97a5"; g.fillStyle = "#dce3ea"; g.font = "bold 14px sans-serif"; g.textAlign = "center";
  for (let d = 0; d < 360; d += 10) {
    const a = d / DEG, inner = d % 30 === 0 ? r - 14 : r - 7;
    g.beginPath(); g.moveTo(Math.sin(a) * inner, -Math.cos(a) * inner); g.lineTo(Math.sin(a) * r, -Math.cos(a) * r); g.stroke();
    if (d % 90 === 0) g.fillText("NESW"[d / 90], Math.sin(a) * (r - 28), -Math.cos(a) * (r - 28) + 5);
  }
  g.restore();
  g.fillStyle = "#ffd33d";
  g.beginPath(); g.moveTo(w / 2, h / 2 - r + 18); g.lineTo(w / 2 - 10, h / 2 + 10); g.lineTo(w / 2 + 10, h / 2 + 10); g.fill();
  g.font = "bold 22px ui-monospace, monospace"; g.textAlign = "center";
  g.fillText(((yaw * DEG + 360) % 360).toFixed(1) + "°", w / 2, h / 2 + 45);
}

function drawTrack() {
  const c = $("track"), g = c.getContext("2d"), w = c.width, h = c.height;
  g.clearRect(0, 0, w, h);
  const pts = state.track.concat(state.fixes);
  if (!pts.length) return;
  let minN = Infinity, maxN = -Infinity, minE = Infinity, maxE = -Infinity;
  for (const p of pts) { minN = Math.min(minN, p.n); maxN = Math.max(maxN, p.n); minE = Math.min(minE, p.e); maxE = Math.max(maxE, p.e); }
  const span = Math.max(maxN - minN, maxE - minE, 10) * 1.15;
  const scale = Math.min(w, h) / span, cn = (minN + maxN) / 2, ce = (minE + maxE) / 2;
  const X = (e) => w / 2 + (e - ce) * scale, Y = (n) => h / 2 - (n - cn) * scale;
  // grid with a labelled spacing
  const step = Math.pow(10, Math.floor(Math.log10(span / 2)));
  g.strokeStyle = "#222c36"; g.fillStyle = "#8a97a5"; g.font = "10px sans-serif"; g.lineWidth = 1;
  for (let e = Math.ceil((ce - span) / step) * step; e < ce + span; e += step) { g.beginPath(); g.moveTo(X(e), 0); g.lineTo(X(e), h); g.stroke(); }
  for (let n = Math.ceil((cn - span) / step) * step; n < cn + span; n += step) { g.beginPath(); g.moveTo(0, Y(n)); g.lineTo(w, Y(n)); g.stroke(); }
  g.fillText(`grid ${step} m`, 6, h - 6);
  g.fillStyle = "#f0883e";
  for (const f of state.fixes) g.fillRect(X(f.e) - 2, Y(f.n) - 2, 4, 4);
  // One path per colour: dead-reckoning stretches (GNSS outage) in red.
  g.lineWidth = 2;
  for (const dr of [false, true]) {
    g.strokeStyle = dr ? "#f85149" : "#58a6ff";
    g.beginPath();
    for (let i = 1; i < state.track.length; ++i) {
      const a = state.track[i - 1], b = state.track[i];
      if (b.dr !== dr) continue;
      g.moveTo(X(a.e), Y(a.n)); g.lineTo(X(b.e), Y(b.n));
    }
    g.stroke();
  }
  const last = state.track[state.track.length - 1];
  if (last && state.nav) {
    const yaw = state.nav.yaw_rad;
    g.save(); g.translate(X(last.e), Y(last.n)); g.rotate(yaw);
    g.fillStyle = "#fff"; g.beginPath(); g.moveTo(0, -9); g.lineTo(-6, 6); g.lineTo(6, 6); g.fill(); g.restore();
  }
}

function drawHistory() {
  const c = $("speed-plot"), g = c.getContext("2d"), w = c.width, h = c.height;
  g.clearRect(0, 0, w, h);
  const hist = state.history;
  if (hist.length < 2) return;
  const t1 = hist[hist.length - 1].t, t0 = t1 - 60;
  const series = [["speed", "#58a6ff"], ["h", "#3fb950"]];
  for (const [k, colour] of series) {
    let lo = Infinity, hi = -Infinity;
    for (const s of hist) if (Number.isFinite(s[k])) { lo = Math.min(lo, s[k]); hi = Math.max(hi, s[k]); }
    if (!Number.isFinite(lo)) continue;
    if (hi - lo < 1) { const m = (hi + lo) / 2; lo = m - 0.5; hi = m + 0.5; }
    g.strokeStyle = colour; g.lineWidth = 1.5; g.beginPath();
    hist.forEach((s, i) => {
      const x = (s.t - t0) / 60 * w, y = h - 4 - (s[k] - lo) / (hi - lo) * (h - 8);
      if (i === 0) g.moveTo(x, y); else g.lineTo(x, y);
    });
    g.stroke();
  }
  g.fillStyle = "#8a97a5"; g.font = "10px sans-serif"; g.fillText("last 60 s: speed (blue), height (green), each scaled", 6, 12);
}

// Log2 latency bins: bin i holds [2^(i+7), 2^(i+8)) ns.
function drawHist(id, bins) {
  const c = $(id), g = c.getContext("2d"), w = c.width, h = c.height;
  g.clearRect(0, 0, w, h);
  const n = bins.length, bw = w / n, max = Math.max(1, ...bins);
  for (let i = 0; i < n; ++i) {
    if (!bins[i]) continue;
    const bh = Math.log10(1 + bins[i]) / Math.log10(1 + max) * (h - 18);
    g.fillStyle = "#58a6ff"; g.fillRect(i * bw + 1, h - 14 - bh, bw - 2, bh);
  }
  g.fillStyle = "#8a97a5"; g.font = "10px sans-serif";
  const labels = { 3: "1 µs", 7: "16 µs", 10: "128 µs", 13: "1 ms", 16: "8 ms", 20: "131 ms" };
  for (const [i, label] of Object.entries(labels)) g.fillText(label, Number(i) * bw, h - 2);
}

function flags(container, names, on, cls) {
  const el = $(container);
  el.replaceChildren(...names.map((f) => {
    const s = document.createElement("span");
    s.className = "flag" + (on.includes(f) ? " on " + cls(f) : "");
    s.dataset.flag = f; s.dataset.on = on.includes(f) ? "1" : "0";
    s.textContent = f.replaceAll("_", " ");
    return s;
  }));
}

function streamRows(tbody, streams, cols) {
  $(tbody).querySelector("tbody").replaceChildren(...streams.map((s) => {
    const tr = document.createElement("tr");
    tr.dataset.name = s.name;
    for (const v of cols(s)) { const td = document.createElement("td"); td.textContent = v; tr.appendChild(td); }
    if (s.flag_names.some((f) => f !== "finished")) tr.classList.add("bad");
    return tr;
  }));
}

// ---- rendering --------------------------------------------------------------------------------
function render() {
  const age = state.navArrival ? (performance.now() - state.navArrival) / 1000 : Infinity;
  const st = $("status");
  if (!state.connected) { st.dataset.state = "disconnected"; st.textContent = "DISCONNECTED from insd — retrying"; }
  else if (!state.nav) { st.dataset.state = "connecting"; st.textContent = "connected, waiting for data…"; }
  else if (age > STALE_S) { st.dataset.state = "stopped"; st.textContent = `DATA STOPPED: no navigation for ${age.toFixed(0)} s`; }
  else { st.dataset.state = "live"; st.textContent = "LIVE"; }
  $("clock").textContent = new Date().toLocaleTimeString();
  if (!state.dirty) return;
  state.dirty = false;
  const m = state.nav;
  if (m) {
    state.renderTimes.push(performance.now());
    if (state.renderTimes.length > 100) state.renderTimes.shift();
    $("nav-values").dataset.tNs = state.navT.toString();
    $("roll").textContent = fmt(m.roll_rad * DEG, 2);
    $("pitch").textContent = fmt(m.pitch_rad * DEG, 2);
    $("yaw").textContent = fmt(((m.yaw_rad * DEG) % 360 + 360) % 360, 2);
    $("nav-t").textContent = fmt(Number(state.navT) / 1e9, 2);
    const v = m.v_ned_m_s, p = m.p_ned_m;
    $("vn").textContent = fmt(v.n, 2); $("ve").textContent = fmt(v.e, 2); $("vd").textContent = fmt(v.d, 2);
    $("speed").textContent = fmt(Math.hypot(v.n ?? NaN, v.e ?? NaN), 2);
    $("pn").textContent = fmt(p.n, 2); $("pe").textContent = fmt(p.e, 2);
    $("height").textContent = fmt(Number.isFinite(m.height_above_takeoff_m) ? m.height_above_takeoff_m : (p.d === null ? NaN : -p.d), 2);
    const pv = m.pos_var_m2;
    $("pos-sigma").textContent = [pv.n, pv.e, pv.d].map((x) => fmt(x === null ? NaN : Math.sqrt(x), 2)).join(" / ");
    $("estimator").textContent = m.estimator;
    $("active").textContent = m.active === 0 ? "primary" : "FALLBACK";
    $("failovers").textContent = String(m.failovers);
    $("failover-reason").textContent = m.failover_reason;
    flags("health-flags", HEALTH_FLAGS, m.health_flags, (f) => (BAD_FLAGS.has(f) ? "bad" : f === "at_rest" ? "good" : ""));
    flags("validity-flags", VALIDITY_FLAGS, m.validity_flags, () => "good");
    drawAttitude(m.roll_rad, m.pitch_rad);
    drawCompass(m.yaw_rad);
    drawTrack();
    drawHistory();
  }
  if (state.gnss) $("gnss-fix").textContent = `${fmt(state.gnss.latitude, 6)}, ${fmt(state.gnss.longitude, 6)}`;
  const d = state.diag;
  if (d) {
    streamRows("sources", d.sources, (s) => [s.name, fmt(s.rate_hz, 1), fmt(s.learned_rate_hz, 1), s.records_in, s.dropped, s.rejected, s.flag_names.join(" ") || "ok"]);
    streamRows("sinks", d.sinks, (s) => [s.name, s.records_in, s.consumed, s.dropped, s.flag_names.join(" ") || "ok"]);
    const dl = d.deadline, us = (ns) => fmt(ns / 1000, 1);
    $("deadline").textContent = `period ${us(dl.period_ns)} µs · cycles ${dl.cycles} · misses ${dl.misses} · skipped ${dl.skipped_periods} · ` +
      `wake-up mean ${us(dl.wake_mean_ns)} max ${us(dl.wake_max_ns)} µs · exec mean ${us(dl.exec_mean_ns)} max ${us(dl.exec_max_ns)} µs · ` +
      `realtime: ${d.realtime_flags.join(", ") || "none"}`;
    drawHist("wake-hist", dl.wake_hist);
    drawHist("exec-hist", dl.exec_hist);
  }
}

window.insdRenderTimes = state.renderTimes;
connect();
setInterval(render, RENDER_MS);
