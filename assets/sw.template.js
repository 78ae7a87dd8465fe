// The app's service worker (written into the build as sw.js by scripts/sw-manifest.mjs from
// assets/sw.template.js; scope: the folder it is served from). On the first visit it caches
// every file of the build (without downloading again what the page has just downloaded); a new
// build has a new version (a hash of its files), so a new cache, and the old one is deleted
// when the new worker takes over. Pages open from the network when
// the server answers (the newest release) and from the cache when it does not; the other files
// come from the cache. It sends nothing anywhere: it only fetches the build's own files from
// the server the page came from.
const VERSION = '__SW_VERSION__';
const FILES = __SW_FILES__;
// The files named by their contents: on the first visit the page has just downloaded them, and
// a name means one content, so they come from the browser's HTTP cache when it has them
// ('force-cache'); the others (the page, the manifest, the icons, the documents) from the server.
const NAMED = __SW_NAMED__;
const PREFIX = 'trencher-mobility-';
const CACHE = PREFIX + VERSION;

self.addEventListener('install', (event) => {
  event.waitUntil(
    caches.open(CACHE)
      .then((cache) => cache.addAll(FILES.map((f) => new Request(f, { cache: NAMED.includes(f) ? 'force-cache' : 'reload' }))))
      .then(() => self.skipWaiting()),
  );
});

self.addEventListener('activate', (event) => {
  event.waitUntil(
    caches.keys()
      .then((keys) => Promise.all(keys.filter((k) => k.startsWith(PREFIX) && k !== CACHE).map((k) => caches.delete(k))))
      .then(() => self.clients.claim()),
  );
});

self.addEventListener('message', (event) => {
  if (event.data === 'version' && event.source) event.source.postMessage({ swVersion: VERSION });
});

self.addEventListener('fetch', (event) => {
  const req = event.request;
  if (req.method !== 'GET') return;
  const url = new URL(req.url);
  if (url.origin !== self.location.origin) return;
  if (req.mode === 'navigate') {
    // The page: the server's if it answers with it, else this build's cached one (whatever the
    // query string: the case lives in it).
    const cached = (fallback) => caches.open(CACHE)
      .then((cache) => cache.match('./').then((r) => r || cache.match('index.html')))
      .then((r) => r || fallback || Response.error());
    event.respondWith(fetch(req).then((r) => (r.ok ? r : cached(r)), () => cached()));
    return;
  }
  event.respondWith(
    caches.open(CACHE)
      .then((cache) => cache.match(req, { ignoreSearch: true }))
      .then((r) => r || fetch(req)),
  );
});
