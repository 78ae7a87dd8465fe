// Writes the build's service worker, DIST/sw.js, from assets/sw.template.js: the list of every
// file in DIST (trunk's hashed names, the manifest and the icons) and a version, the hash of
// their names and contents, so each release has its own cache and replaces the previous one.
// It also switches registration on in DIST/index.html (the `service-worker` meta, empty in the
// source: a build without this step registers no worker). Run after scripts/wasm-opt.mjs (which
// changes the wasm and index.html).
//
// Usage: node scripts/sw-manifest.mjs DIST
import crypto from 'node:crypto';
import fs from 'node:fs';
import path from 'node:path';
import url from 'node:url';

const here = path.dirname(url.fileURLToPath(import.meta.url));
const dist = process.argv[2] || 'dist';
const indexPath = path.join(dist, 'index.html');
if (!fs.existsSync(indexPath)) {
  console.error(`sw-manifest.mjs: no index.html in ${dist}`);
  process.exit(2);
}
const meta = /<meta name="service-worker" content="[^"]*">/;
const index = fs.readFileSync(indexPath, 'utf8');
if (!meta.test(index)) {
  console.error(`sw-manifest.mjs: ${indexPath} has no <meta name="service-worker" content="">`);
  process.exit(2);
}
fs.writeFileSync(indexPath, index.replace(meta, '<meta name="service-worker" content="sw.js">'));

const walk = (dir) => fs.readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
  const p = path.join(dir, e.name);
  return e.isDirectory() ? walk(p) : [p];
});
const files = walk(dist)
  .map((p) => path.relative(dist, p).split(path.sep).join('/'))
  .filter((f) => f !== 'sw.js' && !f.endsWith('.opt'))
  .sort();
const hash = crypto.createHash('sha256');
for (const f of files) {
  hash.update(f);
  hash.update('\0');
  hash.update(fs.readFileSync(path.join(dist, f)));
  hash.update('\0');
}
const template = fs.readFileSync(path.join(here, '..', 'assets', 'sw.template.js'), 'utf8');
hash.update(template);
const version = hash.digest('hex').slice(0, 16);
// The files named by their contents (trunk's hashed names, and scripts/wasm-opt.mjs's for the
// wasm files): a name means one content, so the service worker may take them from the
// browser's HTTP cache, where the first visit's page has just put them.
const contentNamed = (f) => /-[0-9a-f]{8,16}(_bg)?\.(js|wasm|css|png)$/.test(f);
// './' is the page itself (what the browser asks for); index.html the same file by name.
const list = ['./', ...files];
const sw = template
  .replace("'__SW_VERSION__'", JSON.stringify(version))
  .replace('__SW_FILES__', JSON.stringify(list, null, 2))
  .replace('__SW_NAMED__', JSON.stringify(files.filter(contentNamed), null, 2));
fs.writeFileSync(path.join(dist, 'sw.js'), sw);
const bytes = files.reduce((n, f) => n + fs.statSync(path.join(dist, f)).size, 0);
console.log(`sw-manifest: ${dist}/sw.js, version ${version}, ${files.length} files (${(bytes / 1024).toFixed(0)} KiB)`);
