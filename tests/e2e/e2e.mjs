// End-to-end test of the release build (dist/), served on 127.0.0.1, in headless Chromium:
// loads the page, moves each slider of the issue, checks that the canvas and the figures
// change, checks the URL round trip, a bad upload, a bad link and an invalid entry, finds no
// console error, and measures input-to-drawn time over 60 slider updates. Writes the timings,
// the wasm size and the first-chart time to docs/performance.md.
//
// Usage: node tests/e2e/e2e.mjs [dist-dir]   (CHROMIUM=/usr/bin/chromium by default)

import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';
import zlib from 'node:zlib';
import crypto from 'node:crypto';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const root = path.resolve(here, '..', '..');
const dist = path.resolve(process.argv[2] || path.join(root, 'dist'));
const browserPath = process.env.CHROMIUM || '/usr/bin/chromium';

let passed = 0;
let failed = 0;
const failures = [];
function check(name, ok, detail = '') {
  if (ok) {
    passed += 1;
    console.log(`ok   ${name}`);
  } else {
    failed += 1;
    failures.push(name);
    console.log(`FAIL ${name} ${detail}`);
  }
}

// --- A static server on 127.0.0.1 only. ---
const types = { '.html': 'text/html', '.js': 'text/javascript', '.wasm': 'application/wasm', '.css': 'text/css', '.svg': 'image/svg+xml' };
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
const base = `http://127.0.0.1:${server.address().port}/`;

const browser = await chromium.launch({
  executablePath: browserPath,
  headless: true,
  args: ['--no-sandbox', '--disable-gpu', '--disable-background-networking', '--disable-component-update',
    '--disable-sync', '--no-first-run', '--disable-quic'],
});

const consoleErrors = [];
async function open(url) {
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1, acceptDownloads: true });
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') consoleErrors.push(m.text()); });
  page.on('pageerror', (e) => consoleErrors.push(String(e)));
  await page.goto(url);
  await page.waitForFunction(() => window.__mobilityFirstChart !== undefined, null, { timeout: 20000 });
  return page;
}

const canvasHash = (page) => page.evaluate(() => document.getElementById('envelope').toDataURL())
  .then((d) => crypto.createHash('sha256').update(d).digest('hex'));
const figures = (page) => page.evaluate(() => document.getElementById('figures').innerText);
const frames = (page) => page.evaluate(() => (window.__mobilityTimings || []).length);
async function settle(page, before) {
  // Wait for a recomputation after `before` timings, then for one more animation frame.
  await page.waitForFunction((n) => (window.__mobilityTimings || []).length > n, before, { timeout: 10000 }).catch(() => {});
  await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => r())));
}

try {
  // --- Load ---
  const page = await open(base);
  const firstChart = await page.evaluate(() => window.__mobilityFirstChart);
  check('first chart drawn', firstChart > 0, `${firstChart}`);
  check('opens on the cohesive base case', (await page.textContent('.case-title')).includes('cohesive'));

  // --- Each slider of the issue moves the chart and the figures ---
  const moves = [
    ['current_speed_ms', 'ArrowRight', 20],
    ['current_angle_deg', 'ArrowRight', 18],
    ['roll_deg', 'ArrowRight', 10],
    ['sensitivity', 'ArrowRight', 6],
    ['residual_displacement_m', 'ArrowRight', 30],
    ['slip_ratio', 'ArrowLeft', 10],
    ['residual_element', 'ArrowRight', 15],
    ['grouser_length_m', 'ArrowLeft', 4],
    ['grouser_height_m', 'ArrowRight', 6],
  ];
  for (const [key, arrow, n] of moves) {
    const h0 = await canvasHash(page);
    const f0 = await figures(page);
    const t0 = await frames(page);
    await page.focus(`#sl-${key}`);
    for (let i = 0; i < n; i += 1) await page.keyboard.press(arrow);
    await settle(page, t0);
    const h1 = await canvasHash(page);
    const f1 = await figures(page);
    check(`slider ${key} redraws the canvas`, h1 !== h0);
    check(`slider ${key} changes the figures`, f1 !== f0);
  }

  // --- Switches ---
  {
    const h0 = await canvasHash(page);
    const t0 = await frames(page);
    await page.check('#flat-track');
    await settle(page, t0);
    check('flat-track switch redraws', (await canvasHash(page)) !== h0);
    const t1 = await frames(page);
    await page.uncheck('#flat-track');
    await settle(page, t1);
  }

  // --- URL round trip ---
  const url = page.url();
  const hashBefore = await canvasHash(page);
  const figBefore = await figures(page);
  check('the URL holds the scenario', url.includes('#v=1&') && url.includes('roll_deg=5'), url.slice(0, 200));
  const page2 = await open(url);
  check('a reloaded link restores the figures exactly', (await figures(page2)) === figBefore);
  check('a reloaded link restores the chart exactly', (await canvasHash(page2)) === hashBefore);
  check('a reloaded link restores the inputs', (await page2.inputValue('#in-roll_deg')) === '5');
  await page2.context().close();

  // --- Invalid entry: marked at the field, chart kept ---
  {
    const h0 = await canvasHash(page);
    await page.fill('#in-roll_deg', 'abc');
    await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
    const invalid = await page.getAttribute('#in-roll_deg', 'aria-invalid');
    const msg = await page.textContent('#err-roll_deg');
    check('non-numeric entry is marked at its field', invalid === 'true' && msg.includes('-30 … 30 °'), msg);
    check('the chart keeps the last valid envelope', (await canvasHash(page)) === h0);
    await page.fill('#in-roll_deg', '99');
    const msg2 = await page.textContent('#err-roll_deg');
    check('out-of-range entry names the allowed range', msg2.includes('out of range') && msg2.includes('-30 … 30 °'), msg2);
    await page.fill('#in-roll_deg', '5');
    check('a valid entry clears the mark', (await page.getAttribute('#in-roll_deg', 'aria-invalid')) === 'false');
  }

  // --- Bad upload: refused with the reason, state kept ---
  {
    const f0 = await figures(page);
    await page.setInputFiles('#upload-json', { name: 'bad.json', mimeType: 'application/json', buffer: Buffer.from('{"soil": 3') });
    await page.waitForSelector('#notice', { timeout: 5000 }).catch(() => {});
    const notice = (await page.textContent('#notice').catch(() => '')) || '';
    check('a malformed upload is refused with the reason', notice.includes('Upload refused') && notice.includes('JSON'), notice);
    check('the current case is kept after a bad upload', (await figures(page)) === f0);
    await page.click('#notice button');
    const good = JSON.parse(fs.readFileSync(path.join(here, 'granular.json'), 'utf8'));
    good.environment.roll_deg = 3;
    const t0 = await frames(page);
    await page.setInputFiles('#upload-json', { name: 'good.json', mimeType: 'application/json', buffer: Buffer.from(JSON.stringify(good)) });
    await settle(page, t0);
    check('a good upload is taken', (await page.textContent('.case-title')).includes('granular') && (await page.inputValue('#in-roll_deg')) === '3');
  }

  // --- Bad links: a message, then the default case ---
  for (const bad of ['#roll_deg=999&wheels=4', `#${'x'.repeat(20000)}`, '#preset=%3Cscript%3E']) {
    const p = await open(base + bad);
    const notice = (await p.textContent('#notice').catch(() => '')) || '';
    check(`bad link ${bad.slice(0, 24)}… shows a message`, notice.includes('could not be read'), notice.slice(0, 120));
    check(`bad link ${bad.slice(0, 24)}… falls back to the default`, (await p.textContent('.case-title')).includes('cohesive'));
    await p.context().close();
  }

  // --- Explain a point ---
  {
    await page.fill('#pt-pitch', '0');
    await page.fill('#pt-strength', '40');
    await page.click('.point-form button');
    await page.waitForSelector('#verdict', { timeout: 5000 }).catch(() => {});
    const v = (await page.textContent('#verdict').catch(() => '')) || '';
    check('explaining a point shows the verdict and margins', v.includes('pitch 0.0°') && v.includes('horizontal margin'), v);
    const rows = await page.$$eval('table.breakdown tbody tr', (r) => r.length);
    check('the breakdown lists per-track rows', rows >= 10, `${rows}`);
  }

  // --- Speed: 150 slider updates, each waited for ---
  const t0 = await frames(page);
  await page.focus('#sl-roll_deg');
  for (let i = 0; i < 150; i += 1) {
    const n = await frames(page);
    await page.keyboard.press(i % 20 < 10 ? 'ArrowRight' : 'ArrowLeft');
    await page.waitForFunction((k) => (window.__mobilityTimings || []).length > k, n, { timeout: 10000 });
  }
  const timings = (await page.evaluate(() => window.__mobilityTimings)).slice(t0).filter((t) => t.total !== null);
  check('at least 50 timed slider updates', timings.length >= 50, `${timings.length}`);
  await page.context().close();

  check('no console error', consoleErrors.length === 0, consoleErrors.join(' | ').slice(0, 500));

  // --- Write docs/performance.md's browser section ---
  const q = (xs, p) => { const s = [...xs].sort((a, b) => a - b); return s[Math.min(s.length - 1, Math.ceil(p * s.length) - 1)]; };
  const stat = (k) => ({ median: q(timings.map((t) => t[k]), 0.5), p95: q(timings.map((t) => t[k]), 0.95) });
  const total = stat('total'); const compute = stat('compute'); const draw = stat('draw');
  const wasm = fs.readdirSync(dist).find((f) => f.endsWith('.wasm'));
  const raw = fs.statSync(path.join(dist, wasm)).size;
  const gz = zlib.gzipSync(fs.readFileSync(path.join(dist, wasm)), { level: 9 }).length;
  const version = browser.version();
  const kb = (b) => `${(b / 1024).toFixed(0)} KiB`;
  const ms = (x) => `${x.toFixed(2)} ms`;
  const section = `<!-- browser:start -->
## Browser: slider to drawn chart

Measured by the end-to-end test (\`node tests/e2e/e2e.mjs\`, run by \`bash scripts/test.sh\`) on
the release build in headless Chromium ${version} (1280×800, device pixel ratio 1), ${new Date().toISOString().slice(0, 10)}:
${timings.length} roll-slider updates by keyboard, each waited for. "Input to drawn" runs from the
input event's time stamp to the end of drawing: in the same task when the app is idle,
otherwise at the next animation frame with the latest input (stale states are dropped). The
machine is a 2-core virtual machine: the 95th percentile moves from run to run with its load
(11–20 ms seen on the same build), the median much less.

| | Median | 95th percentile | Goal |
|---|---:|---:|---|
| Input to drawn | ${ms(total.median)} | ${ms(total.p95)} | 95th percentile < 16 ms: ${total.p95 < 16 ? 'met' : '**not met**'} |
| Compute (envelope) | ${ms(compute.median)} | ${ms(compute.p95)} | |
| Draw (canvas) | ${ms(draw.median)} | ${ms(draw.p95)} | |

| Release wasm | Size | Goal |
|---|---:|---|
| Raw | ${kb(raw)} (${raw} bytes) | |
| gzip -9 | ${kb(gz)} (${gz} bytes) | < 400 KB: ${gz < 400000 ? 'met' : '**not met**'} |

First chart drawn ${ms(firstChart)} after navigation (goal within 1.5 s: ${firstChart < 1500 ? 'met' : '**not met**'}).
<!-- browser:end -->
`;
  const perfFile = path.join(root, 'docs', 'performance.md');
  let doc = fs.readFileSync(perfFile, 'utf8');
  doc = doc.includes('<!-- browser:start -->')
    ? doc.replace(/<!-- browser:start -->[\s\S]*<!-- browser:end -->\n?/, section)
    : `${doc.trimEnd()}\n\n${section}`;
  fs.writeFileSync(perfFile, doc);
  console.log(`input→drawn median ${ms(total.median)}, p95 ${ms(total.p95)}; compute p95 ${ms(compute.p95)}; draw p95 ${ms(draw.p95)}; wasm ${kb(raw)} raw, ${kb(gz)} gzip; first chart ${ms(firstChart)}`);
  // Speed is measured and written down, never asserted (a loaded machine must not fail the
  // suite); the size is deterministic and is checked.
  check('gzip wasm under 400 KB', gz < 400 * 1000, kb(gz));
} catch (e) {
  check('end-to-end run completed', false, String(e && e.stack || e));
} finally {
  await browser.close();
  server.close();
}

console.log(`e2e: ${passed} passed, ${failed} failed`);
if (failed > 0) {
  console.log(`failed: ${failures.join('; ')}`);
  process.exit(1);
}
