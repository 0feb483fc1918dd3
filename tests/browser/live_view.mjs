// The live view in headless Chromium against a real persontrackd replaying the simulated demo
// walk: the page draws the tracks the daemon's TRACKS lines carry for the same scan (count, ids,
// positions within 5 cm), shows a person's details on hover, turns a drawn polygon into zones
// YAML that persontrackd accepts, and reconnects by itself after the daemon restarts. Saves a
// screenshot (docs/live-view.png with PT_UPDATE_SCREENSHOT=1).
//   node live_view.mjs BUILD_DIR CHROMIUM
import {spawn, execFileSync} from "node:child_process";
import fs from "node:fs";
import net from "node:net";
import path from "node:path";
import {fileURLToPath} from "node:url";
import puppeteer from "puppeteer-core";

const [build, chromium] = process.argv.slice(2);
const source = path.resolve(path.dirname(fileURLToPath(import.meta.url)), "../..");
const scratch = path.join(build, "test-scratch", "browser");
fs.mkdirSync(scratch, {recursive: true});
const sleep = ms => new Promise(r => setTimeout(r, ms));
let failures = 0;
function check(ok, what) {
  console.log(`${ok ? "ok  " : "FAIL"} ${what}`);
  if (!ok) failures++;
}

// The scene: the demo walk (40 frames), a line and a count zone, the room's frame.
const pcap = path.join(scratch, "walk.pcap"), meta = path.join(scratch, "walk.json");
const zones = path.join(scratch, "zones.yaml");
execFileSync(path.join(build, "persontrack"),
             ["sim", path.join(source, "tools/scenarios/demo-512x10.yaml"), "--out", pcap,
              "--meta-out", meta, "--frames", "40", "-q"]);
fs.writeFileSync(zones, "zones:\n  - {name: aisle, kind: line, line: [[3, 3.8], [8, 3.8]]}\n" +
                 "  - {name: south, kind: count, polygon: [[4, 0.5], [9, 0.5], [9, 3], [4, 3]]}\n");

function daemonArgs(httpPort) {
  const set = ["sensor.metadata=" + meta, "sensor.bind=127.0.0.1", "sensor.lidar_port=0",
               "sensor.imu_port=0", "output.tcp.listen=127.0.0.1:0",
               `output.http.listen=127.0.0.1:${httpPort}`, "zones.file=" + zones,
               "zones.state_file=", "zones.history_db=", "site.x=0.6", "site.y=3.5", "site.z=1.3"];
  return ["--replay", pcap, "--loop"].concat(set.flatMap(s => ["--set", s]));
}

// persontrackd and its TRACKS lines by frame id (the newest of each id: the replay loops).
async function startDaemon(httpPort, name) {
  const log = path.join(scratch, name + ".log");
  const child = spawn(path.join(build, "persontrackd"), daemonArgs(httpPort),
                      {stdio: ["ignore", fs.openSync(log, "w"), fs.openSync(log, "a")]});
  let tcp = 0, http = 0;
  for (let i = 0; i < 300 && !(tcp && http); i++) {
    await sleep(100);
    const text = fs.readFileSync(log, "utf8");
    const t = /track stream on tcp \S+ \(port (\d+)\)/.exec(text);
    const h = /live view on http:\/\/\S+ \(port (\d+)\)/.exec(text);
    if (t) tcp = Number(t[1]);
    if (h) http = Number(h[1]);
  }
  if (!tcp || !http) throw new Error(`persontrackd did not start: ${fs.readFileSync(log, "utf8")}`);
  const tracks = new Map();
  const socket = net.connect(tcp, "127.0.0.1");
  let rest = "";
  socket.on("data", chunk => {
    const lines = (rest + chunk).split("\n");
    rest = lines.pop();
    for (const line of lines) {
      const j = JSON.parse(line);
      if (j.class === "TRACKS") tracks.set(j.frame_id, j.tracks);
    }
  });
  socket.on("error", () => {});
  const exited = new Promise(r => child.on("exit", code => r(code)));
  return {child, http, tracks, socket, exited};
}

// The page's tracks against the TRACKS line of the scan it shows.
async function compareTracks(page, daemon, samples) {
  let compared = 0, last = null;
  for (let i = 0; i < 200 && compared < samples; i++) {
    await sleep(150);
    const s = await page.evaluate(() => ({frame_id: ptState.frame_id, tracks: ptState.tracks}));
    const line = daemon.tracks.get(s.frame_id);
    if (!line || s.tracks.length === 0 || s.frame_id === last) continue;
    last = s.frame_id;
    compared++;
    const ids = s.tracks.map(t => t.id).join(",");
    check(s.tracks.length === line.length && ids === line.map(t => t.id).join(","),
          `frame ${s.frame_id}: tracks ${ids} on the page, ${line.map(t => t.id)} in TRACKS`);
    for (let k = 0; k < Math.min(s.tracks.length, line.length); k++) {
      const d = Math.hypot(s.tracks[k].x - line[k].x, s.tracks[k].y - line[k].y);
      check(d < 0.05, `frame ${s.frame_id} track ${line[k].id}: ${(d * 100).toFixed(1)} cm apart`);
    }
  }
  check(compared === samples, `${compared} of ${samples} frames with tracks compared`);
}

async function checkHover(page) {
  const at = await page.evaluate(() => {
    const t = ptState.tracks[0];
    const [px, py] = toScreen(t.x, t.y);
    return {id: t.id, x: px / devicePixelRatio, y: py / devicePixelRatio};
  });
  await page.mouse.move(at.x, at.y);
  await sleep(50);
  await page.mouse.move(at.x + 1, at.y);
  const tip = await page.$eval("#tip", e => ({shown: e.style.display, text: e.textContent}));
  check(tip.shown === "block" && tip.text.startsWith("person "),
        `hover over a track shows its details: ${JSON.stringify(tip.text.split("\n")[0])}`);
}

// The wheel zooms about the pointer, a drag pans.
async function checkPanZoom(page) {
  const before = await page.evaluate(() => ({...view}));
  await page.mouse.move(450, 320);
  await page.mouse.wheel({deltaY: -400});
  await sleep(50);
  const zoomed = await page.evaluate(() => ({...view}));
  check(zoomed.scale > before.scale * 1.5, `wheel zooms in: ${before.scale.toFixed(1)} -> ` +
        `${zoomed.scale.toFixed(1)} px/m`);
  await page.mouse.down();
  await page.mouse.move(550, 380, {steps: 5});
  await page.mouse.up();
  const panned = await page.evaluate(() => ({...view}));
  check(Math.hypot(panned.cx - zoomed.cx, panned.cy - zoomed.cy) > 0.1, "a drag pans the view");
  await page.click("#fit");
  // Fit works on the newest frame, whose 99 % extent differs a little from the first one's (a
  // loaded machine may skip frames), so the check allows 15 %: the zoom above was 1.5x or more.
  const fitted = await page.evaluate(() => ({...view}));
  check(Math.abs(fitted.scale - before.scale) < 0.15 * before.scale &&
            Math.hypot(fitted.cx - before.cx, fitted.cy - before.cy) < 1,
        `fit returns to the room: ${fitted.scale.toFixed(1)} px/m (first fit ` +
            `${before.scale.toFixed(1)}), centre ${fitted.cx.toFixed(2)}, ${fitted.cy.toFixed(2)} m`);
}

// Draws a triangle, takes the YAML and has persontrackd --check-config load it as a zones file.
async function checkDrawZone(page) {
  await page.click("#draw-count");
  for (const [x, y] of [[300, 300], [420, 300], [360, 400]]) {
    await page.mouse.click(x, y);
    await sleep(30);
  }
  await page.mouse.click(360, 400, {clickCount: 2});
  await sleep(100);
  const yaml = await page.evaluate(() => ptState.yaml || "");
  check(/kind: count\n\s+polygon: \[\[/.test(yaml), "a drawn zone gives zones-file YAML");
  const file = path.join(scratch, "drawn-zones.yaml");
  fs.writeFileSync(file, "zones:\n" + yaml);
  let ok = true;
  try {
    execFileSync(path.join(build, "persontrackd"),
                 ["--check-config", "--set", "sensor.metadata=" + meta, "--set", "zones.file=" + file],
                 {stdio: "pipe"});
  } catch (e) {
    ok = false;
    console.log(String(e.stdout) + String(e.stderr));
  }
  check(ok, "persontrackd --check-config accepts the drawn zone");
  await page.click("#yaml-close");
}

async function main() {
  let daemon = await startDaemon(0, "first");
  const port = daemon.http;
  const browser = await puppeteer.launch({executablePath: chromium, headless: true,
      args: ["--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage"]});
  try {
    const page = await browser.newPage();
    await page.setViewport({width: 900, height: 640});
    const external = [];
    page.on("request", r => { if (!r.url().startsWith(`http://127.0.0.1:${port}/`) &&
                                  !r.url().startsWith(`ws://127.0.0.1:${port}/`)) external.push(r.url()); });
    const errors = [];
    page.on("pageerror", e => errors.push(String(e)));
    await page.goto(`http://127.0.0.1:${port}/`);
    await page.waitForFunction(() => ptState.tracks.length > 0 && ptState.drawn_frames > 0,
                               {timeout: 120000});
    check(true, "the page drew tracks");
    await compareTracks(page, daemon, 5);
    await checkHover(page);
    await page.waitForFunction(() => ptState.tracks.length > 0, {timeout: 60000});
    const shot = path.join(scratch, "live-view.png");
    await page.screenshot({path: shot});
    if (process.env.PT_UPDATE_SCREENSHOT === "1")
      fs.copyFileSync(shot, path.join(source, "docs", "live-view.png"));
    await checkPanZoom(page);
    await checkDrawZone(page);

    // The daemon restarts on the same port: the page notices, then reconnects by itself.
    daemon.socket.destroy();
    daemon.child.kill("SIGTERM");
    check(await daemon.exited === 0, "persontrackd exits 0 on SIGTERM");
    await page.waitForFunction(() => !ptState.connected, {timeout: 30000});
    const before = await page.evaluate(() => ptState.frames);
    daemon = await startDaemon(port, "second");
    await page.waitForFunction(b => ptState.connected && ptState.frames > b + 5 &&
                               ptState.tracks.length > 0, {timeout: 120000}, before);
    check(await page.evaluate(() => ptState.reconnects) >= 1, "the page reconnected by itself");
    await compareTracks(page, daemon, 3);
    check(errors.length === 0, `no script errors ${errors.join("; ")}`);
    check(external.length === 0, `nothing loaded from elsewhere ${external.join(" ")}`);
  } finally {
    await browser.close();
    daemon.socket.destroy();
    daemon.child.kill("SIGTERM");
    await daemon.exited;
  }
}

main().then(() => {
  console.log(failures ? `${failures} checks failed` : "all checks passed");
  process.exit(failures ? 1 : 0);
}, e => {
  console.log("FAIL", e.stack || e);
  process.exit(1);
});
