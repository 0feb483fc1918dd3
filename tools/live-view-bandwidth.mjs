#!/usr/bin/env node
// Measures what one live-view browser costs on the wire (docs/live-view.md, "Bandwidth"):
// simulates SCENARIO, replays it in a loop through persontrackd with output.http on, reads the
// WebSocket for SECONDS and prints frames/s, bytes/frame and bytes/s. Uses the `ws` package
// that tests/browser's npm ci installs.
//   tools/live-view-bandwidth.mjs BUILD_DIR SCENARIO.yaml [SECONDS] [MAX_FPS]
import {spawn, execFileSync} from "node:child_process";
import fs from "node:fs";
import path from "node:path";
import {createRequire} from "node:module";
import {fileURLToPath} from "node:url";

const source = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "..");
const require = createRequire(path.join(source, "tests/browser/package.json"));
const WebSocket = require("ws");
const [build, scenario, seconds = "20", fps = "10"] = process.argv.slice(2);
if (!build || !scenario) {
  console.error("usage: tools/live-view-bandwidth.mjs BUILD_DIR SCENARIO.yaml [SECONDS] [MAX_FPS]");
  process.exit(64);
}
const dir = fs.mkdtempSync("/tmp/pt-bandwidth-");
const pcap = path.join(dir, "s.pcap"), meta = path.join(dir, "s.json"), log = path.join(dir, "d.log");
execFileSync(path.join(build, "persontrack"),
             ["sim", scenario, "--out", pcap, "--meta-out", meta, "--frames", "150", "-q"]);
const set = ["sensor.metadata=" + meta, "sensor.bind=127.0.0.1", "sensor.lidar_port=0",
             "sensor.imu_port=0", "output.tcp.listen=", "output.http.listen=127.0.0.1:0",
             `output.http.max_fps=${fps}`];
const daemon = spawn(path.join(build, "persontrackd"),
                     ["--replay", pcap, "--loop"].concat(set.flatMap(s => ["--set", s])),
                     {stdio: ["ignore", fs.openSync(log, "w"), fs.openSync(log, "a")]});
let port = 0;
for (let i = 0; i < 300 && !port; i++) {
  await new Promise(r => setTimeout(r, 100));
  const m = /live view on http:\/\/\S+ \(port (\d+)\)/.exec(fs.readFileSync(log, "utf8"));
  if (m) port = Number(m[1]);
}
if (!port) { console.error(fs.readFileSync(log, "utf8")); process.exit(1); }
const ws = new WebSocket(`ws://127.0.0.1:${port}/ws`);
let frames = 0, bytes = 0, points = 0, mode = "", t0 = 0;
ws.on("message", data => {
  const f = JSON.parse(data);
  mode = `${f.sensor.model} ${f.sensor.mode}`;
  if (!f.background_ready) return;  // measured once the model is built and labels flow
  if (!t0) { t0 = Date.now(); return; }
  frames++; bytes += data.length; points += f.points.length / 3;
});
await new Promise(r => setTimeout(r, Number(seconds) * 1000 + 3000));
const s = (Date.now() - t0) / 1000;
console.log(`${path.basename(scenario)} (${mode}), max_fps ${fps}: ${(frames / s).toFixed(1)} ` +
            `frames/s, ${Math.round(bytes / frames)} bytes/frame (${Math.round(points / frames)} ` +
            `points), ${Math.round(bytes / s / 1000)} kB/s per browser`);
ws.close();
daemon.kill("SIGTERM");
await new Promise(r => daemon.on("exit", r));
fs.rmSync(dir, {recursive: true});
