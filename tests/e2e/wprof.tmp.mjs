// Temporary: CPU profile of the map worker during 500-sample maps. node tests/e2e/wprof.tmp.mjs DIST
import { serve, launch, openApp, e2eSetup } from './harness.mjs';
import fs from 'node:fs';
const { args, browserPath } = e2eSetup(import.meta.url);
const dir = args[0];
const { server, base } = await serve(dir);
const browser = await launch(browserPath);
const page = await openApp(browser, base, []);
const cdp = await browser.newBrowserCDPSession();
let pending = new Map(); let nextId = 1; let session = null;
cdp.on('Target.receivedMessageFromTarget', (e) => {
  const m = JSON.parse(e.message);
  if (m.id && pending.has(m.id)) { pending.get(m.id)(m); pending.delete(m.id); }
});
const send = (method, params = {}) => new Promise((res) => {
  const id = nextId++; pending.set(id, res);
  cdp.send('Target.sendMessageToTarget', { sessionId: session, message: JSON.stringify({ id, method, params }) });
});
await page.evaluate(() => document.getElementById('prob-summary').click());
await page.waitForFunction(() => document.getElementById('prob-box').dataset.worker === 'ready', null, { timeout: 20000 });
const { targetInfos } = await cdp.send('Target.getTargets');
const workers = targetInfos.filter((t) => t.type === 'worker');
console.log(workers.map((w) => w.url));
const w = workers[0];
({ sessionId: session } = await cdp.send('Target.attachToTarget', { targetId: w.targetId, flatten: false }));
await send('Profiler.enable');
await send('Profiler.setSamplingInterval', { interval: 100 });
await page.click('#prob-usual');
await page.waitForFunction(() => (window.__mobilityProbability || {}).done === true, null, { timeout: 60000 });
await send('Profiler.start');
for (let k = 0; k < 4; k += 1) {
  await page.evaluate(() => { const s = document.querySelector('input[type=range]'); s.stepUp(); s.dispatchEvent(new Event('input', { bubbles: true })); });
  await page.waitForTimeout(100);
  await page.waitForFunction(() => (window.__mobilityProbability || {}).done === true, null, { timeout: 60000 });
}
const prof = await send('Profiler.stop');
fs.writeFileSync('/tmp/worker.cpuprofile', JSON.stringify(prof.result.profile));
const p = prof.result.profile;
const self = new Map();
const byId = new Map(p.nodes.map((n) => [n.id, n]));
const dt = p.timeDeltas; let total = 0;
p.samples.forEach((id, i) => { const n = byId.get(id); const k = n.callFrame.functionName || '(anon ' + n.callFrame.url + ')'; self.set(k, (self.get(k) || 0) + (dt[i] || 0)); total += dt[i] || 0; });
const top = [...self.entries()].sort((a, b) => b[1] - a[1]).slice(0, 40);
for (const [k, v] of top) console.log((100 * v / total).toFixed(1).padStart(5), '%', k.slice(0, 150));
await browser.close(); server.close();
