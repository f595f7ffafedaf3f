// Hostile and careless clients against a running insd (web sink with max_clients = 64 and a
// 256 KiB client queue, tests/web/web_test.cpp). Two steps:
//   node robustness.mjs abuse WS_URL WITNESS.txt   while insd runs; prints /stats.json at the end
//   node robustness.mjs check RECORDING WITNESS.txt after it exited: the sinks lost nothing
// Throughout the abuse one well-behaved client receives every /nav message insd recorded
// between its first and last one (WITNESS.txt: the t_ns it received).
import WebSocket from "ws";
import net from "node:net";
import http from "node:http";
import crypto from "node:crypto";
import fs from "node:fs";
import path from "node:path";
import { fail, sleep } from "./common.mjs";

const SUB = "foxglove.websocket.v1";

function getJson(url) {
  return new Promise((resolve, reject) => {
    http.get(url, (res) => {
      let body = "";
      res.on("data", (d) => { body += d; });
      res.on("end", () => resolve({ status: res.statusCode, body }));
    }).on("error", reject);
  });
}

function request(url, method, headers = {}) {
  return new Promise((resolve, reject) => {
    const req = http.request(url, { method, headers }, (res) => { res.resume(); res.on("end", () => resolve(res.statusCode)); });
    req.on("error", reject);
    req.end();
  });
}

// A Foxglove client over the ws package: resolves its channels, records what arrives.
function client(url) {
  const ws = new WebSocket(url, [SUB]);
  ws.binaryType = "nodebuffer";
  const c = { ws, channels: new Map(), statuses: [], binary: [], info: null };
  c.ready = new Promise((resolve, reject) => {
    ws.on("message", (data, isBinary) => {
      if (isBinary) { c.binary.push(data); return; }
      const m = JSON.parse(data.toString());
      if (m.op === "serverInfo") c.info = m;
      if (m.op === "status") c.statuses.push(m);
      if (m.op === "advertise") { for (const ch of m.channels) c.channels.set(ch.topic, ch.id); resolve(c); }
    });
    ws.on("error", reject);
    ws.on("close", () => reject(new Error("closed before advertise")));
  });
  c.closed = new Promise((resolve) => ws.on("close", resolve));
  return c;
}

// A raw TCP WebSocket client: the handshake by hand, then whatever bytes we like.
function rawClient(port, { protocol = SUB } = {}) {
  return new Promise((resolve, reject) => {
    const s = net.connect(port, "127.0.0.1");
    const key = crypto.randomBytes(16).toString("base64");
    let head = "";
    s.on("error", () => {});
    s.on("connect", () => {
      s.write(`GET / HTTP/1.1\r\nHost: 127.0.0.1\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n` +
              `Sec-WebSocket-Key: ${key}\r\nSec-WebSocket-Version: 13\r\n` +
              (protocol ? `Sec-WebSocket-Protocol: ${protocol}\r\n` : "") + "\r\n");
    });
    const onData = (d) => {
      head += d.toString("latin1");
      if (head.includes("\r\n\r\n")) { s.off("data", onData); resolve({ s, status: Number(head.split(" ")[1]) }); }
    };
    s.on("data", onData);
    s.on("close", () => resolve({ s, status: 0 }));
    setTimeout(() => reject(new Error("no handshake answer")), 5000);
  });
}

// A client-to-server frame: FIN + opcode, masked unless told otherwise.
function frame(opcode, payload, { mask = true } = {}) {
  const len = payload.length;
  const head = [0x80 | opcode];
  if (len < 126) head.push((mask ? 0x80 : 0) | len);
  else { head.push((mask ? 0x80 : 0) | 126, len >> 8, len & 0xff); }
  const key = crypto.randomBytes(4);
  const body = Buffer.from(payload);
  if (mask) for (let i = 0; i < body.length; ++i) body[i] ^= key[i % 4];
  return Buffer.concat([Buffer.from(head), mask ? key : Buffer.alloc(0), body]);
}

async function waitFor(what, predicate, seconds) {
  for (let i = 0; i < seconds * 10; ++i) { if (await predicate()) return; await sleep(100); }
  fail(`timed out waiting for ${what}`);
}

async function abuse(url, witnessFile) {
  const u = new URL(url);
  const port = Number(u.port);
  const httpBase = `http://${u.host}`;
  // A refused connection is closed at once (a reset here). Right after the crowd of step 6 leaves,
  // the server may not have seen all of them go yet and still be full, so a stats request retries
  // for a while, as any client refused at max_clients would; a server that stays unreachable fails.
  const stats = async () => {
    for (let attempt = 0; ; ++attempt) {
      try { return JSON.parse((await getJson(`${httpBase}/stats.json`)).body); } catch (e) {
        if (attempt >= 50 || !["ECONNRESET", "EPIPE", "ECONNREFUSED"].includes(e.code)) throw e;
        await sleep(100);
      }
    }
  };

  // The well-behaved witness.
  const witness = await client(url).ready;
  witness.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 7, channelId: witness.channels.get("/nav") }] }));

  // 1. 50 clients connect at once, each subscribes and gets data, then leaves (half politely, half abruptly).
  const fifty = await Promise.all(Array.from({ length: 50 }, () => client(url).ready));
  for (const c of fifty) c.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: c.channels.get("/nav") }] }));
  await waitFor("data on each of 50 clients", () => fifty.every((c) => c.binary.length > 0), 10);
  fifty.forEach((c, i) => (i % 2 ? c.ws.close() : c.ws.terminate()));
  await Promise.all(fifty.map((c) => c.closed));
  await waitFor("the server to let the 50 go", async () => (await stats()).ws_now === 1, 10);
  console.log("50 clients connected, received data and left");

  // 2. A client that subscribes to everything and never reads.
  const stalled = await rawClient(port);
  if (stalled.status !== 101) fail(`stalled client handshake: ${stalled.status}`);
  stalled.s.pause();
  const all = Array.from({ length: 9 }, (_, i) => ({ id: i, channelId: i + 1 }));
  stalled.s.write(frame(0x1, JSON.stringify({ op: "subscribe", subscriptions: all })));

  // 3. Malformed and oversized frames, each on its own connection.
  const unmasked = await rawClient(port);
  unmasked.s.write(frame(0x1, '{"op":"subscribe","subscriptions":[]}', { mask: false }));
  const badOpcode = await rawClient(port);
  badOpcode.s.write(frame(0x3, "x"));
  const big = await client(url).ready;
  big.ws.send("x".repeat(100 * 1024));
  await big.closed;
  const garbage = net.connect(port, "127.0.0.1");
  garbage.on("error", () => {});
  garbage.write("\x16\x03\x01 this is not HTTP at all\r\n\r\n");

  // 4. Requests that are refused with a status, the connection staying useful.
  const asker = await client(url).ready;
  const before = (await stats()).bad_requests;
  asker.ws.send("not json");
  // Deep nesting within max_frame_kb (64 KiB), on a thread with a 256 kB stack: refused, not a crash.
  asker.ws.send("[".repeat(30000) + "]".repeat(30000));
  asker.ws.send('{"op":"subscribe","subscriptions":' + "[".repeat(60000));
  asker.ws.send(JSON.stringify({ op: "setParameters", parameters: [{ name: "/x", value: 1 }] }));
  asker.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 1, channelId: 9999 }, { id: 2, channelId: 0 }] }));
  asker.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: -1, channelId: 1 }, { id: 3 }] }));
  asker.ws.send(JSON.stringify({ op: "unsubscribe", subscriptionIds: [12345] }));
  asker.ws.send(Buffer.from([1, 2, 3, 4]));
  asker.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 4, channelId: asker.channels.get("/nav") }] }));
  asker.ws.send(JSON.stringify({ op: "subscribe", subscriptions: [{ id: 4, channelId: asker.channels.get("/imu") }] }));
  await waitFor("the refused requests' answers and /nav on the same connection", () => asker.statuses.length >= 9 && asker.binary.length > 5, 10);
  const after = await stats();
  if (after.unknown_channel < 2) fail(`unknown_channel ${after.unknown_channel}, expected 2`);
  if (after.bad_requests - before < 7) fail(`bad_requests grew by ${after.bad_requests - before}, expected >= 7`);
  asker.ws.close();

  // 5. HTTP: read-only, nothing outside the dashboard's files.
  if ((await getJson(`${httpBase}/`)).status !== 200) fail("GET / is not 200");
  if ((await getJson(`${httpBase}/no-such-file`)).status !== 404) fail("a missing file is not 404");
  if ((await getJson(`${httpBase}/../../etc/passwd`)).status !== 404) fail("a path outside the dashboard is not 404");
  if ((await request(`${httpBase}/`, "POST")) !== 405) fail("POST is not 405");
  const noProto = await rawClient(port, { protocol: null });
  if (noProto.status !== 400) fail(`a WebSocket without the Foxglove subprotocol got ${noProto.status}, expected 400`);

  // 6. More connections than max_clients at once: the surplus is refused, the rest work.
  const crowd = await Promise.all(Array.from({ length: 70 }, () => rawClient(port).catch(() => ({ status: 0 }))));
  const accepted = crowd.filter((c) => c.status === 101).length;
  if (accepted > 64) fail(`${accepted} connections accepted beyond max_clients = 64`);
  for (const c of crowd) c.s?.destroy();

  await waitFor("the stalled client to be dropped", async () => (await stats()).dropped_slow >= 1, 20);
  await waitFor("the frame violations to be counted", async () => (await stats()).bad_frames >= 3, 10);
  const s = await stats();
  if (s.refused_full < 1) fail("no connection refused at max_clients");
  stalled.s.destroy(); unmasked.s.destroy(); badOpcode.s.destroy(); garbage.destroy();

  // The witness saw every navigation cycle: consecutive /nav timestamps one period (10 ms) apart.
  await sleep(300);
  const ts = witness.binary.map((b) => b.readBigUInt64LE(5));
  let gaps = 0;
  for (let i = 1; i < ts.length; ++i) if (ts[i] - ts[i - 1] > 15_000_000n) ++gaps;  // compared with the recording in check
  if (ts.length < 100) fail(`witness got only ${ts.length} /nav messages`);
  if (s.handover_dropped !== 0) fail(`${s.handover_dropped} messages dropped behind the server thread`);
  witness.ws.close();
  console.log(`witness: ${ts.length} /nav messages, ${gaps} gaps over 15 ms; ${crowd.length} at once: ${accepted} accepted`);
  console.log(`stats: ${JSON.stringify(s)}`);
  fs.writeFileSync(witnessFile, ts.map(String).join("\n") + "\n");
}

// The recorder's and the web sink's rings dropped nothing (the last diagnostics row's sinks
// column: name:in/consumed/dropped/malformed/rate_hz;...) and the estimator kept its deadlines.
function check(rec, witnessFile) {
  const lines = fs.readFileSync(path.join(rec, "diagnostics0", "data.csv"), "utf8").trim().split("\n");
  const header = lines[0].split(",");
  const last = lines[lines.length - 1].split(",");
  const sinks = last[header.findIndex((h) => h.startsWith("sinks"))].split(";").filter(Boolean);
  const misses = last[header.findIndex((h) => h.startsWith("misses"))];
  const cycles = last[header.findIndex((h) => h.startsWith("cycles"))];
  for (const entry of sinks) {
    const [name, counts] = entry.split(":");
    const [recordsIn, , dropped] = counts.split("/").map(Number);
    if (recordsIn <= 0) fail(`sink ${name} received nothing`);
    if (dropped !== 0) fail(`sink ${name} dropped ${dropped} records`);
  }
  // insd kept its deadlines while it was abused: a web sink that blocked the estimator (a lock, a
  // socket write on the real-time path) would miss most cycles of the abuse. 5 % leaves room for a
  // loaded, unprivileged CI machine; runs here saw 0 misses in about 1000 cycles.
  if (!(Number(cycles) > 500)) fail(`deadline: only ${cycles} cycles recorded`);
  if (Number(misses) > 0.05 * Number(cycles)) fail(`deadline: ${misses} misses in ${cycles} cycles while clients abused the web sink`);
  const navT = fs.readFileSync(path.join(rec, "nav0", "data.csv"), "utf8").trim().split("\n").slice(1).map((l) => l.split(",")[0]);
  const got = fs.readFileSync(witnessFile, "utf8").trim().split("\n");
  const first = navT.indexOf(got[0]), lastIdx = navT.indexOf(got[got.length - 1]);
  if (first < 0 || lastIdx < 0) fail("the witness's /nav messages are not in the recording");
  const want = navT.slice(first, lastIdx + 1);
  const seen = new Set(got);
  const missing = want.filter((t) => !seen.has(t));
  if (missing.length) fail(`the well-behaved client missed ${missing.length} of ${want.length} recorded /nav messages (first ${missing[0]})`);
  console.log(`sinks without a drop: ${sinks.join(" ")}; witness received all ${want.length} recorded /nav between its first and last; ` +
              `deadline: ${misses} misses in ${cycles} cycles`);
}

const [mode, arg, arg2] = process.argv.slice(2);
if (mode === "abuse") await abuse(arg, arg2);
else if (mode === "check") check(arg, arg2);
else fail("usage: robustness.mjs abuse WS_URL | check RECORDING");
process.exit(0);
