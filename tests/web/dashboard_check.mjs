// The dashboard in a real browser: Debian's headless Chromium, driven over the DevTools protocol
// (a small client on the pinned `ws` package, no browser download). Two steps, run by
// tests/web/web_test.cpp:
//   node dashboard_check.mjs view HTTP_URL OUT.json SCREENSHOT.png
//     open the page while insd runs, wait for live data, read the displayed values from the DOM,
//     check the drawings are not blank, save a screenshot; then wait for insd to stop and check
//     the page says the data stopped
//   node dashboard_check.mjs check OUT.json RECORDING_DIR
//     the displayed values are the recorded NavState of the displayed timestamp
import WebSocket from "ws";
import { spawn } from "node:child_process";
import fs from "node:fs";
import os from "node:os";
import path from "node:path";
import { readCsv, num, fail, readJson, writeJson, sleep } from "./common.mjs";

function launchChromium() {
  const profile = fs.mkdtempSync(path.join(os.tmpdir(), "insd-chromium-"));
  const args = ["--headless", "--disable-gpu", "--no-first-run", "--no-default-browser-check", "--remote-debugging-port=0",
    // A page the test opens is not a hidden tab: no timer throttling (the view must redraw >= 10 Hz).
    "--disable-dev-shm-usage", "--disable-background-timer-throttling", "--disable-renderer-backgrounding", "--disable-backgrounding-occluded-windows",
    `--user-data-dir=${profile}`, "--window-size=1400,1700", "about:blank"];
  if (process.getuid && process.getuid() === 0) args.unshift("--no-sandbox");  // as root (CI): Chromium refuses its sandbox
  const bin = process.env.CHROMIUM ?? "chromium";
  const proc = spawn(bin, args, { stdio: ["ignore", "ignore", "pipe"] });
  const endpoint = new Promise((resolve, reject) => {
    let err = "";
    proc.stderr.on("data", (d) => {
      err += d.toString();
      const m = err.match(/DevTools listening on (ws:\/\/\S+)/);
      if (m) resolve(m[1]);
    });
    proc.on("exit", (code) => reject(new Error(`${bin} exited (${code}): ${err.slice(-2000)}`)));
    setTimeout(() => reject(new Error(`${bin} did not start: ${err.slice(-2000)}`)), 30000);
  });
  return { proc, endpoint, profile };
}

// A DevTools protocol connection to the browser, with one flattened session on a page.
async function cdp(endpoint) {
  const ws = new WebSocket(endpoint, { perMessageDeflate: false });
  await new Promise((resolve, reject) => { ws.on("open", resolve); ws.on("error", reject); });
  let next = 1;
  const pending = new Map();
  const listeners = [];
  ws.on("message", (data) => {
    const m = JSON.parse(data.toString());
    if (m.id && pending.has(m.id)) {
      const { resolve, reject } = pending.get(m.id);
      pending.delete(m.id);
      if (m.error) reject(new Error(JSON.stringify(m.error))); else resolve(m.result);
    } else if (m.method) {
      for (const l of listeners) l(m);
    }
  });
  const send = (method, params = {}, sessionId = undefined) => new Promise((resolve, reject) => {
    const id = next++;
    pending.set(id, { resolve, reject });
    ws.send(JSON.stringify({ id, method, params, sessionId }));
  });
  return { ws, send, on: (f) => listeners.push(f) };
}

async function view(url, out, screenshot, insdPid) {
  const chrome = launchChromium();
  try {
    const c = await cdp(await chrome.endpoint);
    const { targetId } = await c.send("Target.createTarget", { url: "about:blank" });
    const { sessionId } = await c.send("Target.attachToTarget", { targetId, flatten: true });
    const s = (method, params) => c.send(method, params, sessionId);
    const exceptions = [];
    c.on((m) => { if (m.method === "Runtime.exceptionThrown") exceptions.push(m.params.exceptionDetails); });
    await s("Runtime.enable");
    await s("Page.enable");
    await s("Emulation.setDeviceMetricsOverride", { width: 1400, height: 1700, deviceScaleFactor: 1, mobile: false });
    await s("Page.navigate", { url });
    const evaluate = async (expression) => {
      const r = await s("Runtime.evaluate", { expression, returnByValue: true, awaitPromise: true });
      if (r.exceptionDetails) throw new Error(`page: ${JSON.stringify(r.exceptionDetails)}`);
      return r.result.value;
    };
    const waitFor = async (what, expression, seconds) => {
      for (let i = 0; i < seconds * 10; ++i) {
        try { if (await evaluate(expression)) return; } catch { /* page still loading */ }
        await sleep(100);
      }
      fail(`timed out waiting for ${what}: status "${await evaluate("document.getElementById('status')?.textContent")}"`);
    };
    await waitFor("live data", "document.getElementById('status').dataset.state === 'live' && !!document.getElementById('nav-values').dataset.tNs", 20);
    await waitFor("diagnostics", "document.querySelectorAll('#sources tbody tr').length > 0", 5);
    await sleep(2500);  // let the robot drive a little: the track has a length
    // The view refreshes at least 10 times a second: judged by the first quartile of the intervals
    // between the page's own redraws of the navigation view (it redraws every 50 ms; a machine
    // loaded far beyond its cores delays many frames, a page built to redraw slower fails anyway).
    const updates = await evaluate(`(() => {
      const t = window.insdRenderTimes.slice(-40), d = [];
      for (let i = 1; i < t.length; ++i) d.push(t[i] - t[i - 1]);
      d.sort((a, b) => a - b);
      return d.length ? 1000 / d[Math.floor(d.length / 4)] : 0; })()`);
    // Read everything displayed in one evaluation, so the values belong to one message.
    const shown = await evaluate(`(() => {
      const t = (id) => document.getElementById(id).textContent;
      const inked = (id) => {  // pixels drawn on a canvas (any alpha)
        const c = document.getElementById(id), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let n = 0; for (let i = 3; i < d.length; i += 4) if (d[i] > 0) ++n; return n / (c.width * c.height);
      };
      const trackColours = (() => {
        const c = document.getElementById('track'), d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
        let ins = 0, gnss = 0;
        for (let i = 0; i < d.length; i += 4) {
          if (d[i] === 0x58 && d[i + 1] === 0xa6 && d[i + 2] === 0xff) ++ins;
          if (d[i] === 0xf0 && d[i + 1] === 0x88 && d[i + 2] === 0x3e) ++gnss;
        }
        return { ins, gnss };
      })();
      const rows = (id) => [...document.querySelectorAll('#' + id + ' tbody tr')].map((r) => [...r.children].map((c) => c.textContent));
      return {
        t_ns: document.getElementById('nav-values').dataset.tNs,
        roll: t('roll'), pitch: t('pitch'), yaw: t('yaw'), vn: t('vn'), ve: t('ve'), vd: t('vd'), speed: t('speed'),
        pn: t('pn'), pe: t('pe'), height: t('height'), estimator: t('estimator'), active: t('active'), failovers: t('failovers'),
        healthOn: [...document.querySelectorAll('#health-flags .flag')].filter((f) => f.dataset.on === '1').map((f) => f.dataset.flag),
        healthAll: document.querySelectorAll('#health-flags .flag').length,
        sources: rows('sources'), sinks: rows('sinks'), deadline: t('deadline'),
        inked: { attitude: inked('attitude'), compass: inked('compass'), track: inked('track'), wake: inked('wake-hist'), exec: inked('exec-hist') },
        trackColours, status: t('status'),
      };
    })()`);
    const shot = await s("Page.captureScreenshot", { format: "png", captureBeyondViewport: true });
    fs.mkdirSync(path.dirname(screenshot), { recursive: true });
    fs.writeFileSync(screenshot, Buffer.from(shot.data, "base64"));
    // insd stops (SIGINT from here, as the test's own stop would): the page must say so.
    process.kill(Number(insdPid), "SIGINT");
    await waitFor("the page to say the data stopped", "['stopped', 'disconnected'].includes(document.getElementById('status').dataset.state)", 30);
    shown.stoppedStatus = await evaluate("document.getElementById('status').textContent");
    shown.updatesPerSecond = updates;
    shown.exceptions = exceptions.map((e) => e.exception?.description ?? e.text);
    writeJson(out, shown);
    console.log(`dashboard: ${JSON.stringify(shown)}`);
    c.ws.close();
  } finally {
    const exited = new Promise((resolve) => chrome.proc.on("exit", resolve));
    chrome.proc.kill("SIGKILL");
    await exited;
    // Chromium's helper processes can still be writing into the profile for a moment after the
    // browser is gone: removing it is clean-up, retried, and never what fails the test.
    for (let attempt = 0; attempt < 10; ++attempt) {
      try {
        fs.rmSync(chrome.profile, { recursive: true, force: true, maxRetries: 5 });
        break;
      } catch {
        await sleep(200);
      }
    }
  }
}

function check(file, rec) {
  const d = readJson(file);
  if (d.exceptions.length) fail(`the page threw: ${d.exceptions.join("; ")}`);
  if (d.updatesPerSecond < 10) fail(`the navigation view redraws at ${d.updatesPerSecond} Hz (first quartile of its redraw intervals), expected >= 10`);
  if (!/STOPPED|DISCONNECTED/.test(d.stoppedStatus)) fail(`after insd stopped the page says "${d.stoppedStatus}"`);
  for (const [canvas, share] of Object.entries(d.inked)) if (!(share > 0.01)) fail(`canvas ${canvas} is blank (${share})`);
  if (d.trackColours.ins < 20) fail(`the track shows no INS path (${d.trackColours.ins} pixels)`);
  if (d.trackColours.gnss < 8) fail(`the track shows no GNSS fix (${d.trackColours.gnss} pixels)`);
  const row = readCsv(path.join(rec, "nav0", "data.csv")).get(d.t_ns);
  if (!row) fail(`the displayed navigation (t_ns ${d.t_ns}) is not in the recording`);
  // Displayed with 2 decimals: within half a unit of the last digit (and a rounding ulp).
  const near = (name, shown, recorded) => {
    if (!(Math.abs(Number(shown) - recorded) <= 0.005 + 1e-9)) fail(`${name}: page shows ${shown}, recorded ${recorded}`);
  };
  near("roll", d.roll, num(row.roll));
  near("pitch", d.pitch, num(row.pitch));
  near("heading", d.yaw, ((num(row.yaw) % 360) + 360) % 360);
  near("v north", d.vn, num(row.v_RS_R_x));
  near("v east", d.ve, num(row.v_RS_R_y));
  near("v down", d.vd, num(row.v_RS_R_z));
  near("north", d.pn, num(row.p_RS_R_x));
  near("east", d.pe, num(row.p_RS_R_y));
  near("height", d.height, -num(row.p_RS_R_z));
  if (d.estimator !== row.estimator) fail(`estimator: page ${d.estimator}, recorded ${row.estimator}`);
  if ((d.active === "primary") !== (row.active === "0")) fail(`active: page ${d.active}, recorded ${row.active}`);
  const health = parseInt(row.health, 16);
  const names = ["initialising", "accel_rejected", "accel_down_weighted", "mag_rejected", "mag_disturbed", "at_rest",
    "gnss_rejected", "dead_reckoning", "numerical_fault", "covariance_bound", "no_mag"];
  const want = names.filter((_, i) => health & (1 << i));
  if (d.healthAll !== names.length || want.join() !== d.healthOn.join()) fail(`health flags: page ${d.healthOn}, recorded ${want}`);
  const sim = d.sources.find((r) => r[0] === "sim");
  if (!sim || !(Number(sim[1]) > 100)) fail(`the source table shows no rate for sim: ${JSON.stringify(d.sources)}`);
  for (const name of ["recorder", "web"]) if (!d.sinks.find((r) => r[0] === name)) fail(`the sink table lacks ${name}`);
  if (!/cycles \d+/.test(d.deadline)) fail(`deadline monitor: "${d.deadline}"`);
  console.log(`the page showed the recorded state of t_ns ${d.t_ns}: roll ${d.roll} pitch ${d.pitch} heading ${d.yaw} deg, ` +
              `v ${d.vn}/${d.ve}/${d.vd} m/s, position ${d.pn}/${d.pe} m, height ${d.height} m; redrawn at ${d.updatesPerSecond.toFixed(1)} Hz`);
}

const [mode, a, b, c, d] = process.argv.slice(2);
if (mode === "view") await view(a, b, c, d);
else if (mode === "check") check(a, b);
else fail("usage: dashboard_check.mjs view URL OUT SCREENSHOT INSD_PID | check OUT RECORDING");
process.exit(0);
