// The probability map's worker (issue 18): a module worker that loads the app's own
// WebAssembly, the same two files the page loaded (from the browser's cache or the service
// worker, so nothing more is downloaded), and computes the map there while the page's main
// thread stays free for the sliders. The first message names the two files; the app's `main`
// sees that it runs in a worker, takes over `onmessage` and answers `{ready: true}`
// (src/app/worker.rs).
self.onmessage = async (ev) => {
  const { js, wasm } = ev.data || {};
  if (!js || !wasm) return;
  try {
    const glue = await import(js);
    await glue.default({ module_or_path: wasm });
  } catch (e) {
    self.postMessage({ error: `the map's worker could not load the app: ${e}` });
  }
};
