// Offline use: registers the build's service worker (sw.js, named by the `service-worker` meta
// that scripts/sw-manifest.mjs fills in; a build without it registers nothing) on http(s) pages
// where the browser has service workers, and never fails the page. When a new release's worker
// takes over a page that an older one controlled, it says "updated" once, in #sw-note.
(function () {
  'use strict';
  try {
    var meta = document.querySelector('meta[name="service-worker"]');
    var script = meta && meta.getAttribute('content');
    if (!script || !/^https?:$/.test(location.protocol) || !('serviceWorker' in navigator)) return;
    var sw = navigator.serviceWorker;
    var hadController = !!sw.controller;
    var shown = false;
    sw.addEventListener('controllerchange', function () {
      if (!hadController) { hadController = true; return; } // The first install: nothing to say.
      if (shown) return;
      shown = true;
      var note = document.getElementById('sw-note');
      if (!note) {
        note = document.createElement('div');
        note.id = 'sw-note';
        note.className = 'sw-note';
        note.setAttribute('role', 'status');
        document.body.appendChild(note);
      }
      note.textContent = '';
      var text = document.createElement('span');
      text.textContent = 'Trencher mobility was updated to the latest release; it works offline.';
      var close = document.createElement('button');
      close.type = 'button';
      close.textContent = 'OK';
      close.addEventListener('click', function () { note.hidden = true; });
      note.appendChild(text);
      note.appendChild(close);
      note.hidden = false;
      window.__mobilityUpdated = (window.__mobilityUpdated || 0) + 1;
    });
    var register = function () {
      sw.register(script, { scope: './' }).catch(function () { /* offline use unavailable */ });
    };
    if (document.readyState === 'complete') register();
    else window.addEventListener('load', register);
  } catch (e) { /* no service worker: the app works online as before */ }
}());
