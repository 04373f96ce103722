// The page's API over the embind module, installed as window.s2m for tests and scripts
// (docs: the spec's "web demo's build and test hook"):
//
//   await window.s2m.ready        resolves once everything is loaded; rejects with the load error
//   window.s2m.version()          "0.1.0"
//   window.s2m.bvhInfo(text)      {ok, joints, frames, fps, error}
//
// New entry points (generate, hipPositions, ...) go here: add them to `api`, using need() for the
// module. Anything else to load before `ready` (database, models) joins the Promise.all below.
import createS2M from './generated/s2m_wasm.mjs';
import wasmUrl from './generated/s2m_wasm.wasm?url';

/** Loads and instantiates the embind module; the .wasm comes from Vite's asset URL. */
export function loadModule() {
  return createS2M({
    locateFile: (path, prefix) => (path.endsWith('.wasm') ? wasmUrl : prefix + path),
  });
}

/** Creates the API object, starts loading, and installs it as target.s2m (window by default). */
export function installApi(target = globalThis) {
  let module = null;
  const need = () => {
    if (!module) throw new Error('s2m: not loaded yet (await window.s2m.ready first)');
    return module;
  };
  const api = {
    ready: Promise.all([loadModule()]).then(([m]) => {
      module = m;
    }),
    version: () => need().version(),
    bvhInfo: (text) => need().bvhInfo(String(text)),
  };
  target.s2m = api;
  return api;
}
