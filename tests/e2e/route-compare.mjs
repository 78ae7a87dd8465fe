// Two builds side by side on the Route view, in turn (A B A B): 30 slider steps with the example
// route and 15 with a 10,000-station route (the one route.mjs makes) each, and the medians and
// 95th percentiles of input to drawn route, the assessment and the strip chart draw
// (window.__mobilityRouteTimings). Measures, never asserts; writes only under target/e2e/.
// Usage: node tests/e2e/route-compare.mjs <dist-A> <dist-B>
import { serve, launch, tenThousandRoute } from './harness.mjs';
const dists = process.argv.slice(2);
const browser = await launch('/usr/bin/chromium');
function pct(xs, p) { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor((p / 100) * s.length))] : NaN; }
const csv = tenThousandRoute();
import fs from 'node:fs'; import path from 'node:path'; import { fileURLToPath } from 'node:url';
const outDir = path.resolve(path.dirname(fileURLToPath(import.meta.url)), '..', '..', 'target', 'e2e'); fs.mkdirSync(outDir, { recursive: true });
const tenK = path.join(outDir, 'ten-thousand.csv'); fs.writeFileSync(tenK, csv);
async function run(dist) {
  const { server, base } = await serve(dist);
  const context = await browser.newContext({ viewport: { width: 1280, height: 800 }, deviceScaleFactor: 1 });
  const page = await context.newPage();
  await page.goto(base);
  await page.waitForFunction(() => window.__mobilityFirstChart !== undefined, null, { timeout: 20000 });
  const timings = () => page.evaluate(() => (window.__mobilityRouteTimings || []).length);
  const settled = (n) => page.waitForFunction((n) => (window.__mobilityRouteTimings || []).length > n && !document.querySelector('.route-busy.on'), n, { timeout: 30000 });
  const out = {};
  async function steps(label, n) {
    await page.focus('#sl-grouser_height_m');
    const start = await timings();
    for (let i = 0; i < n; i++) { const t = await timings(); await page.keyboard.press(i % 2 ? 'ArrowLeft' : 'ArrowRight'); await settled(t); }
    const list = (await page.evaluate(() => window.__mobilityRouteTimings)).slice(start);
    const f = (k) => list.map((x) => x[k]).filter(Number.isFinite);
    out[label] = { c2d: [pct(f('changeToDrawnMs'), 50), pct(f('changeToDrawnMs'), 95)], assess: [pct(f('assessMs'), 50), pct(f('assessMs'), 95)], draw: pct(f('drawMs'), 50), frames: pct(f('frames'), 50) };
  }
  let t = await timings(); await page.click('#route-example'); await settled(t);
  await steps('example', 30);
  t = await timings(); await page.setInputFiles('#route-file', tenK); await settled(t);
  await steps('10k', 15);
  await context.close(); server.close();
  return out;
}
for (let round = 0; round < 2; round++) for (const d of dists) { const r = await run(d); console.log(round, d, JSON.stringify(r, (k, v) => typeof v === 'number' ? Math.round(v * 10) / 10 : v)); }
await browser.close();
