// The probability map's worker (issue 18): a module worker that loads the worker's own
// WebAssembly (src/map_worker.rs: the model without the page, built for speed; the service
// worker keeps it offline) and computes the map there while the page's main thread stays free
// for the sliders. The first message names its two files (the page reads them from its
// `map-worker` meta); the worker's `main` takes over `onmessage` and answers `{ready: true}`
// (src/app/worker.rs).
self.onmessage = async (ev) => {
  const { js, wasm } = ev.data || {};
  if (!js || !wasm) return;
  try {
    const glue = await import(js);
    await glue.default({ module_or_path: wasm });
  } catch (e) {
    self.postMessage({ error: `the map's worker could not load its wasm: ${e}` });
  }
};
