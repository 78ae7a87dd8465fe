// What the end-to-end tests share (tests/e2e/e2e.mjs, tests/e2e/route.mjs): a tally of named
// checks, a static server for the release build on 127.0.0.1 only, and headless Debian
// Chromium with the flags this closed network needs.

import { chromium } from 'playwright-core';
import http from 'node:http';
import fs from 'node:fs';
import path from 'node:path';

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
