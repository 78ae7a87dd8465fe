// Shrinks the release wasm of a trunk build with binaryen's wasm-opt (the npm package, pinned in
// scripts/binaryen/package.json; Debian's binaryen 108 builds an app that crashes) and writes
// the new file's sha384 into the integrity attribute of index.html's preload link, so the
// browser accepts it. Trunk's own wasm-opt step is off (`data-wasm-opt="0"`): it would download
// a binary.
//
// Usage: node scripts/wasm-opt.mjs DIST [LEVEL]   (LEVEL: -Oz by default, repeated to convergence)
import { execFileSync } from 'node:child_process';
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import url from 'node:url';
import zlib from 'node:zlib';

const here = path.dirname(url.fileURLToPath(import.meta.url));
const dist = process.argv[2] || 'dist';
const level = process.argv[3] || '-Oz';
const bin = path.join(here, 'binaryen', 'node_modules', '.bin', 'wasm-opt');
const wasm = fs.readdirSync(dist).find((f) => f.endsWith('_bg.wasm'));
if (!wasm) {
  console.error(`wasm-opt.mjs: no *_bg.wasm in ${dist}`);
  process.exit(2);
}
const file = path.join(dist, wasm);
const before = fs.readFileSync(file);
// The features rustc 1.95 and wasm-bindgen 0.2.130 emit for wasm32-unknown-unknown.
const features = ['--enable-bulk-memory', '--enable-nontrapping-float-to-int', '--enable-sign-ext',
  '--enable-reference-types', '--enable-multivalue', '--enable-mutable-globals'];
const tmp = `${file}.opt`;
// --converge repeats the passes until the file stops shrinking: 3 kB less gzip than one round
// (431,094 → 428,121 bytes on 2026-12-16), for about a minute and a half more of build time.
execFileSync(bin, [level, '--converge', ...features, file, '-o', tmp], { stdio: 'inherit' });
fs.renameSync(tmp, file);
const after = fs.readFileSync(file);
const sri = (b) => `sha384-${crypto.createHash('sha384').update(b).digest('base64')}`;
const indexPath = path.join(dist, 'index.html');
const index = fs.readFileSync(indexPath, 'utf8');
const old = sri(before);
if (!index.includes(old)) {
  console.error(`wasm-opt.mjs: index.html has no integrity ${old} for ${wasm}`);
  process.exit(2);
}
fs.writeFileSync(indexPath, index.split(old).join(sri(after)));
const gz = (b) => zlib.gzipSync(b, { level: 9 }).length;
const kib = (n) => `${(n / 1024).toFixed(0)} KiB`;
console.log(`wasm-opt ${level}: ${wasm} ${kib(before.length)} → ${kib(after.length)} raw, ${kib(gz(before))} → ${kib(gz(after))} gzip`);
