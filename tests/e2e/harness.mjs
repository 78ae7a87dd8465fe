// What the end-to-end tests share (tests/e2e/e2e.mjs, route.mjs, profile.mjs, tool-force.mjs, setups.mjs, stop.mjs):
// a tally of named checks, a static server for the release build on 127.0.0.1 only, headless
// Debian Chromium with the flags this closed network needs, and the timing of one slider update
// (Chrome's task accounting, the wait until drawn).

import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

/// A tally: `check(name, ok, detail)` prints one line and counts it.
export function tally() {
  const t = { passed: 0, failed: 0, failures: [] };
  t.check = (name, ok, detail = '') => {
    if (ok) {
      t.passed += 1;
      console.log(`ok   ${name}`);
    } else {
      t.failed += 1;
      t.failures.push(name);
      console.log(`FAIL ${name} ${detail}`);
    }
  };
  return t;
}

/// Serves `dist` on 127.0.0.1 at a free port: `{ server, base }`.
export async function serve(dist) {
  const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.svg': 'image/svg+xml',
    '.webmanifest': 'application/manifest+json', '.png': 'image/png' };
  const server = http.createServer((req, res) => {
    const url = new URL(req.url, 'http://127.0.0.1');
    let file = path.join(dist, decodeURIComponent(url.pathname));
    if (!file.startsWith(dist)) { res.writeHead(403); res.end(); return; }
    if (fs.existsSync(file) && fs.statSync(file).isDirectory()) file = path.join(file, 'index.html');
    if (!fs.existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': types[path.extname(file)] || 'application/octet-stream' });
    fs.createReadStream(file).pipe(res);
  });
  await new Promise((r) => server.listen(0, '127.0.0.1', r));
  return { server, base: `http://127.0.0.1:${server.address().port}/` };
}

/// Headless Chromium (playwright gives each launch a fresh profile directory).
export function launch(executablePath) {
  return chromium.launch({
    executablePath,
    headless: true,
    args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
      '--disable-sync', '--no-first-run', '--disable-quic'],
  });
}

/// Chrome's task accounting now [ms] (CDP `Performance.getMetrics`, after `Performance.enable`):
/// `task`, all main-thread tasks (TaskDuration), and `devtools`, the DevTools protocol commands
/// among them (DevToolsCommandDuration): a test's own calls into the page, such as reading these
/// metrics or the evaluate below; and `thread`, the main thread's CPU time (ThreadTime), which
/// a loaded machine moves less than the wall-clock task time.
export async function taskMetrics(cdp) {
  const { metrics } = await cdp.send('Performance.getMetrics');
  const v = (k) => (metrics.find((m) => m.name === k) || { value: 0 }).value * 1000;
  return { task: v('TaskDuration'), devtools: v('DevToolsCommandDuration'), thread: v('ThreadTime') };
}

/// For `page.evaluate(drawnThenFrame, k)`: resolves once the app has recorded its timing number
/// k (the update is drawn), then after the next animation frame (two requestAnimationFrame
/// callbacks). One protocol call: the former `waitForFunction` + a second evaluate cost 3.0 ms
/// of TaskDuration per step with no update at all (1.9 ms of it DevTools commands), this one
/// 1.7 ms (0.6 ms), measured idle on the 2-core VM.
export const drawnThenFrame = (k) => new Promise((resolve, reject) => {
  const until = performance.now() + 10000;
  const poll = () => {
    if ((window.__mobilityTimings || []).length > k) requestAnimationFrame(() => requestAnimationFrame(resolve));
    else if (performance.now() > until) reject(new Error('no update drawn within 10 s'));
    else requestAnimationFrame(poll);
  };
  poll();
});

/// An action on the page (`act`, awaited), timed as the e2e times a slider step: Chrome's
/// TaskDuration less the DevTools commands (`busy`; `taskDuration` and `devtools` as counted)
/// and the main thread's CPU time (`cpu`), across the action, the drawing it causes and the
/// next animation frame. `n` is the index of the app's timing record for it in
/// `window.__mobilityTimings`; with `wait` false (an action that draws nothing) only the next
/// animation frame is waited for.
export async function timedAct(page, cdp, act, wait = true) {
  const n = await page.evaluate(() => (window.__mobilityTimings || []).length);
  const m0 = await taskMetrics(cdp);
  await act();
  await page.evaluate(drawnThenFrame, wait ? n : n - 1);
  const m1 = await taskMetrics(cdp);
  const taskDuration = m1.task - m0.task;
  const devtools = m1.devtools - m0.devtools;
  return { busy: taskDuration - devtools, taskDuration, devtools, cpu: m1.thread - m0.thread, n };
}

/// One key press on the focused control, timed by [`timedAct`].
export function timedKey(page, cdp, key) {
  return timedAct(page, cdp, () => page.keyboard.press(key));
}

// The e2e's 10,000-station route (route.mjs, route-compare.mjs; the same one as
// tests/support/routes.rs): a seabed of two sines, clay and sand in blocks of 2,500 stations,
// strengths with a ±20 % range.
export function tenThousandRoute() {
  let csv = 'kp_km,depth_m,soil,strength,strength_low,strength_high\n';
  for (let i = 0; i < 10000; i += 1) {
    const kp = (i * 0.002).toFixed(4);
    const depth = (40 + 3 * Math.sin(i / 40) + 0.5 * Math.sin(i / 7)).toFixed(3);
    const soil = Math.floor(i / 2500) % 2 ? 'granular' : 'cohesive';
    const x = soil === 'granular' ? 30 + 25 * Math.sin(i / 300) : 35 + 20 * Math.sin(i / 200);
    csv += `${kp},${depth},${soil},${x.toFixed(1)},${(x * 0.8).toFixed(1)},${(x * 1.2).toFixed(1)}\n`;
  }
  return csv;
}

/// The median, the mean of the two middle values of an even count (the probes' figure).
export const median = (xs) => { const s = [...xs].sort((a, b) => a - b); return (s[Math.floor((s.length - 1) / 2)] + s[Math.ceil((s.length - 1) / 2)]) / 2; };
/// The p-quantile of `xs` (the nearest rank: the smallest value with at least p of them at or
/// below it), and the median and 95th percentile of field `k` over a list of timings.
export const quantile = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.max(0, Math.ceil(p * s.length) - 1))]; };
export const stats = (ts, k) => ({ median: quantile(ts.map((x) => x[k]), 0.5), p95: quantile(ts.map((x) => x[k]), 0.95) });

/// What every e2e script starts with: the project's root, the build to serve (the first
/// argument that is not a flag, else dist/), the flags, target/e2e/ for what it writes, and
/// the browser to drive (CHROMIUM, Debian's by default).
export function e2eSetup(metaUrl) {
  const root = path.resolve(path.dirname(fileURLToPath(metaUrl)), '..', '..');
  const args = process.argv.slice(2);
  const dist = path.resolve(args.find((a) => !a.startsWith('--')) || path.join(root, 'dist'));
  const outDir = path.join(root, 'target', 'e2e');
  fs.mkdirSync(outDir, { recursive: true });
  return { root, args, dist, outDir, browserPath: process.env.CHROMIUM || '/usr/bin/chromium' };
}

/// A new page at `url` (1280 wide unless `viewport` says), its console errors and page errors
/// collected into `errors`, once the app has drawn its first chart.
export async function openApp(browser, url, errors, viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.__mobilityFirstChart !== undefined, null, { timeout: 20000 });
  return page;
}

/// The tally's last line and the exit status.
export function finish(t, label = '') {
  console.log(`\n${label}${t.passed} passed, ${t.failed} failed${t.failures.length ? `: ${t.failures.join('; ')}` : ''}`);
  process.exit(t.failed ? 1 : 0);
}
