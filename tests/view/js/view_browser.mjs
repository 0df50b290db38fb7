// Drives headeye view's page in Debian's chromium, headless, with
// puppeteer-core (pinned in tools/package.json), for view_test.cc:
//
//   node view_browser.mjs CASE URL [ARGS...]
//
//   pose URL SCRIPT.json REFERENCE.json   load the script; pose(t) at
//       several times equals the reference frames (from the model, in the
//       C++ test) to 1e-3 deg, and window.headeye.frames equals them too
//   screenshots URL SCRIPT.json T1 T2 OUT_DIR   PNGs of the 3-D view at two
//       times (view-a.png, view-b.png) and of the page at T2
//       (view-page.png); the pixels around each eye differ, the background
//       does not
//   controls URL SCRIPT.json   scrub, play and pause at two speeds, loop
//   bad-script URL SCRIPT.json FIELD   load() rejects naming FIELD and the
//       page shows it
//   load-time URL SCRIPT.json MAX_MS   open the page and load the script
//       (five tries, each in a fresh tab, after a first tab has started the
//       browser's GPU process); prints the times, fails when the fastest
//       is above MAX_MS
//
// Prints one JSON line of what it measured; exits 1 with the reason on a
// failed check.

import { readFile, mkdir } from 'node:fs/promises';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const toolsDir = process.env.HEADEYE_TOOLS_DIR || path.resolve(here, '../../../tools');
const require = createRequire(path.join(toolsDir, 'package.json'));
const puppeteer = require('puppeteer-core');

const chromium = process.env.HEADEYE_CHROMIUM || '/usr/bin/chromium';
const [kind, url, ...args] = process.argv.slice(2);

function fail(message) {
  console.error(`view_browser ${kind}: ${message}`);
  process.exitCode = 1;
}

const browser = await puppeteer.launch({
  executablePath: chromium,
  headless: true,
  // No sandbox: the tests run as root in CI. SwiftShader gives WebGL
  // without a GPU.
  args: ['--no-sandbox', '--use-angle=swiftshader', '--enable-unsafe-swiftshader',
    '--ignore-gpu-blocklist', '--window-size=1280,900'],
});
try {
  // The browser's first page starts its GPU process (SwiftShader here),
  // a cost of the browser once per session rather than of the page: the
  // page is opened once in a tab of its own before the one that is timed.
  if (kind === 'load-time') {
    const warm = await browser.newPage();
    await warm.goto(url, { waitUntil: 'load' });
    await warm.close();
  }
  const page = await browser.newPage();
  await page.setViewport({ width: 1280, height: 900 });
  const consoleErrors = [];
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  // A refused script is a 400, which chromium logs as a failed resource.
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().startsWith('Failed to load resource')) consoleErrors.push(m.text());
  });
  const opened = Date.now();
  await page.goto(url, { waitUntil: 'load' });
  await page.waitForFunction(() => window.headeye !== undefined && window.headeye.ready !== null);
  await page.evaluate(() => window.headeye.ready);
  const pageMs = Date.now() - opened;

  if (kind === 'pose') {
    const script = await readFile(args[0], 'utf8');
    const reference = JSON.parse(await readFile(args[1], 'utf8'));
    await page.evaluate((s) => window.headeye.load(s), script);
    const fps = reference.fps;
    const frames = reference.frames;
    const t0 = frames[0].time_s;
    // Frame times across the clip, and times between frames (the page
    // shows the nearest frame).
    const picks = [0, 1, Math.floor(frames.length / 7), Math.floor(frames.length / 3),
      Math.floor(frames.length / 2), Math.floor(frames.length * 0.71), frames.length - 1];
    const times = [];
    for (const i of picks) times.push(frames[i].time_s);
    for (const i of picks.slice(1, -1)) times.push(frames[i].time_s + 0.3 / fps);
    const poses = await page.evaluate((ts) => ts.map((t) => window.headeye.pose(t)), times);
    let worst = 0;
    const check = (label, got, want) => {
      const error = Math.abs(got - want);
      worst = Math.max(worst, error);
      if (!(error <= 1e-3)) fail(`${label}: page ${got}, frames ${want}`);
    };
    times.forEach((t, k) => {
      const f = frames[Math.min(frames.length - 1, Math.max(0, Math.round((t - t0) * fps)))];
      const p = poses[k];
      check(`t=${t} head yaw`, p.head.yaw, f.head_yaw_deg);
      check(`t=${t} head pitch`, p.head.pitch, f.head_pitch_deg);
      check(`t=${t} left eye yaw`, p.leftEye.yaw, f.left_eye_yaw_deg);
      check(`t=${t} left eye pitch`, p.leftEye.pitch, f.left_eye_pitch_deg);
      check(`t=${t} right eye yaw`, p.rightEye.yaw, f.right_eye_yaw_deg);
      check(`t=${t} right eye pitch`, p.rightEye.pitch, f.right_eye_pitch_deg);
      check(`t=${t} lid`, p.lid, f.eyelid_closure);
      check(`t=${t} upper lid`, p.upperLid, f.upper_lid_deg);
    });
    // The frames the page holds are the model's, every field, every bit.
    const mismatch = await page.evaluate((want) => {
      const got = window.headeye.frames;
      if (got.length !== want.length) return `count ${got.length} vs ${want.length}`;
      for (let i = 0; i < want.length; ++i) {
        for (const [k, v] of Object.entries(want[i])) {
          if (got[i][k] !== v) return `frame ${i} ${k}: ${got[i][k]} vs ${v}`;
        }
      }
      return '';
    }, frames);
    if (mismatch) fail(`window.headeye.frames: ${mismatch}`);
    console.log(JSON.stringify({ times: times.length, worst_deg: worst }));
  } else if (kind === 'screenshots') {
    const script = await readFile(args[0], 'utf8');
    const [t1, t2] = [Number(args[1]), Number(args[2])];
    const outDir = args[3];
    await mkdir(outDir, { recursive: true });
    await page.evaluate((s) => window.headeye.load(s), script);
    const stage = await page.$('#stage');
    const shots = [];
    for (const [t, name] of [[t1, 'view-a.png'], [t2, 'view-b.png']]) {
      await page.evaluate((tt) => window.headeye.seek(tt), t);
      await stage.screenshot({ path: path.join(outDir, name) });
      shots.push(await page.evaluate(() => window.headeye.snapshot()));
    }
    // The whole page at the second time, for the docs.
    await page.screenshot({ path: path.join(outDir, 'view-page.png') });
    const [a, b] = shots;
    // Pixels that differ by more than a little in a box around a point.
    const diffIn = (x0, y0, half) => {
      let n = 0;
      for (let y = Math.max(0, Math.round(y0 - half)); y < Math.min(a.height, y0 + half); ++y) {
        for (let x = Math.max(0, Math.round(x0 - half)); x < Math.min(a.width, x0 + half); ++x) {
          const k = 4 * (y * a.width + x);
          const d = Math.abs(a.pixels[k] - b.pixels[k]) + Math.abs(a.pixels[k + 1] - b.pixels[k + 1]) +
            Math.abs(a.pixels[k + 2] - b.pixels[k + 2]);
          if (d > 24) ++n;
        }
      }
      return n;
    };
    const result = {};
    for (const eye of ['leftEye', 'rightEye']) {
      const [pa, pb] = [a.eyes[eye], b.eyes[eye]];
      result[eye] = diffIn((pa.x + pb.x) / 2, (pa.y + pb.y) / 2, 12);
      if (result[eye] < 20) fail(`${eye}: only ${result[eye]} pixels changed around it`);
    }
    // The corners are background, far from the head: unchanged.
    result.corners = diffIn(15, 15, 15) + diffIn(a.width - 15, 15, 15);
    if (result.corners !== 0) fail(`${result.corners} background pixels changed`);
    console.log(JSON.stringify(result));
  } else if (kind === 'controls') {
    // The scrub bar shows the frame it points at; play advances the time
    // at the chosen speed and pause stops it; the end loops to the start.
    const script = await readFile(args[0], 'utf8');
    const loaded = await page.evaluate((s) => window.headeye.load(s), script);
    const k = Math.floor(loaded.count / 3);
    const scrubbed = await page.evaluate((k) => {
      const scrub = document.getElementById('scrub');
      scrub.value = String(k);
      scrub.dispatchEvent(new Event('input'));
      return { pose: window.headeye.pose(), frame: window.headeye.frames[k] };
    }, k);
    if (Math.abs(scrubbed.pose.time - scrubbed.frame.time_s) > 1e-9 ||
        Math.abs(scrubbed.pose.head.yaw - scrubbed.frame.head_yaw_deg) > 1e-3) {
      fail(`scrubbing to frame ${k} shows t=${scrubbed.pose.time}, head yaw ${scrubbed.pose.head.yaw}`);
    }
    const advance = async (speed, ms) => {
      await page.select('#speed', speed);
      // From the start, so that the run does not reach the end and loop.
      const before = await page.evaluate(() => window.headeye.pose(window.headeye.frames[0].time_s).time);
      await page.click('#play');
      await new Promise((r) => setTimeout(r, ms));
      await page.click('#play');  // pause
      const after = await page.evaluate(() => window.headeye.pose().time);
      await new Promise((r) => setTimeout(r, 200));
      const still = await page.evaluate(() => window.headeye.pose().time);
      if (still !== after) fail(`paused at ${after} s, the time went on to ${still} s`);
      return after - before;
    };
    const normal = await advance('1', 600);
    const fast = await advance('4', 500);
    // Wall-clock pauses are approximate; the rates must still show.
    if (!(normal > 0.2 && normal < 1.2)) fail(`0.6 s of play at 1x advanced ${normal} s`);
    if (!(fast > 2 * normal * 5 / 6)) fail(`0.5 s at 4x advanced ${fast} s against ${normal} s in 0.6 s at 1x`);
    // Loop: from the last frame, play wraps to the start.
    const end = await page.evaluate(() => {
      const f = window.headeye.frames;
      window.headeye.seek(f[f.length - 1].time_s - 0.05);
      return f[f.length - 1].time_s;
    });
    await page.select('#speed', '1');
    await page.click('#play');
    await new Promise((r) => setTimeout(r, 500));
    await page.click('#play');
    const wrapped = await page.evaluate(() => window.headeye.pose().time);
    if (!(wrapped < end - 0.1)) fail(`looping from the end, the time is ${wrapped} s (end ${end} s)`);
    console.log(JSON.stringify({ k, normal, fast, wrapped }));
  } else if (kind === 'bad-script') {
    const script = await readFile(args[0], 'utf8');
    const field = args[1];
    const message = await page.evaluate((s) => window.headeye.load(s).then(
      () => 'resolved', (e) => String(e.message)), script);
    if (message === 'resolved') fail('load() resolved for a bad script');
    if (!message.includes(field)) fail(`the rejection "${message}" does not name ${field}`);
    const shown = await page.$eval('#error', (e) => e.textContent);
    if (!shown.includes(field)) fail(`the page shows "${shown}", without ${field}`);
    console.log(JSON.stringify({ message, shown }));
  } else if (kind === 'load-time') {
    // Each try opens the page in a fresh tab and loads the clip in it; on a
    // machine that other jobs share, the fastest of five is the page's
    // own cost. All five are printed.
    const script = await readFile(args[0], 'utf8');
    const maxMs = Number(args[1]);
    const tries = [{ page_ms: pageMs }];
    for (let k = 0; k < 5; ++k) {
      const tab = k === 0 ? page : await browser.newPage();
      let openMs = pageMs;
      if (k > 0) {
        const t = Date.now();
        await tab.goto(url, { waitUntil: 'load' });
        await tab.waitForFunction(() => window.headeye !== undefined && window.headeye.ready !== null);
        await tab.evaluate(() => window.headeye.ready);
        openMs = Date.now() - t;
      }
      const started = Date.now();
      const loaded = await tab.evaluate((s) => window.headeye.load(s), script);
      const loadMs = Date.now() - started;
      if (loaded.count !== 36001) fail(`${loaded.count} frames, not 36001`);
      tries[k] = { page_ms: openMs, load_ms: loadMs, total_ms: openMs + loadMs, in_page_ms: Math.round(loaded.ms) };
      if (k > 0) await tab.close();
    }
    const best = Math.min(...tries.map((t) => t.total_ms));
    console.log(JSON.stringify({ frames: 36001, best_total_ms: best, tries }));
    if (best > maxMs) fail(`opening the page and showing the clip took ${best} ms at best (> ${maxMs})`);
  } else {
    fail(`unknown case ${kind}`);
  }
  if (consoleErrors.length > 0) fail(`the page logged errors: ${consoleErrors.join('; ')}`);
} finally {
  await browser.close();
}
