// The page's API over the embind module, installed as window.s2m for tests and scripts
// (docs: the spec's "web demo's build and test hook"):
//
//   await window.s2m.ready        resolves once the module, the lexicon and the database are loaded;
//                                 rejects with the load error
//   window.s2m.version()          "0.1.0"
//   window.s2m.bvhInfo(text)      {ok, joints, frames, fps, error}
//   await window.s2m.generate(storyText, sceneJsonOrNull[, {blend, seed, llm}])
//                                 -> {frameCount, fps, ms, report}: report is the parsed report object
//                                 (the spec's Report section), ms the module's generation time; the
//                                 view shows the result. sceneJsonOrNull: a scene's JSON text (or
//                                 object), null for the built-in scene. blend: the page's setting
//                                 ("inertial" by default); llm: {url, model, apiKey} to schedule with
//                                 an LLM (the page's endpoint field), else the rule-based scheduler.
//                                 Rejects with the module's error.
//   window.s2m.hipPositions()     [[x, z], ...] per frame of the last result: the Hips bone's world
//                                 position in the skeleton the page renders, each frame's pose applied
//   window.s2m.bvh()              the last result as BVH text
//   window.s2m.glb()              the last result as binary glTF (Uint8Array)
//   await window.s2m.loadGlb(bytes)  parses GLB bytes with three.js's GLTFLoader:
//                                 {animations: [{name, duration, tracks, times}]} (times: the
//                                 frame count of the first track, the time accessor's count)
//   window.s2m.module()           the embind module itself (Module.hipPositions etc.)
//   window.s2m.timing             {fetchedAt, lexiconMs, databaseMs, readyAt, firstMotionAt}: *At are
//                                 performance.now() (ms since the page's navigation began) when the
//                                 module and data had arrived, ready resolved, the first motion was
//                                 shown; *Ms how long loadLexicon and loadDatabase took
import createS2M from './generated/s2m_wasm.mjs';
import wasmUrl from './generated/s2m_wasm.wasm?url';
import lexiconUrl from './generated/lexicon.s2mlex?url';
import databaseUrl from './generated/default.s2mdb?url';
import defaultSceneText from './generated/default_scene.json?raw';
import { scheduleWithLlm } from './generated/llm_fetch.mjs';

export { defaultSceneText };

/** Loads and instantiates the embind module; the .wasm comes from Vite's asset URL. */
export function loadModule() {
  return createS2M({
    locateFile: (path, prefix) => (path.endsWith('.wasm') ? wasmUrl : prefix + path),
  });
}

async function fetchBytes(url, what) {
  const r = await fetch(url);
  if (!r.ok) throw new Error(`s2m: could not load ${what} (HTTP ${r.status})`);
  return new Uint8Array(await r.arrayBuffer());
}

/** Creates the API object, starts loading, and installs it as target.s2m (window by default). */
export function installApi(target = globalThis) {
  let module = null;
  let view = null;           // the renderer (viewer.js): show(result), hipPositions()
  let settings = () => ({}); // the page's settings: {blend, seed, llm}
  let last = null;
  const need = () => {
    if (!module) throw new Error('s2m: not loaded yet (await window.s2m.ready first)');
    return module;
  };

  const ready = Promise.all([
    loadModule(),
    fetchBytes(lexiconUrl, 'data/lexicon.s2mlex'),
    fetchBytes(databaseUrl, 'data/default.s2mdb'),
  ]).then(([m, lexicon, database]) => {
    const t0 = performance.now();
    api.timing.fetchedAt = t0;
    const lex = m.loadLexicon(lexicon);
    if (!lex.ok) throw new Error(`s2m: loadLexicon: ${lex.error}`);
    const t1 = performance.now();
    const db = m.loadDatabase(database);
    if (!db.ok) throw new Error(`s2m: loadDatabase: ${db.error}`);
    api.timing.lexiconMs = t1 - t0;
    api.timing.databaseMs = performance.now() - t1;
    module = m;
    api.timing.readyAt = performance.now();
  });

  async function generate(storyText, sceneJsonOrNull = null, options = {}) {
    const m = need();
    const opts = { blend: 'inertial', seed: 0, llm: null, ...settings(), ...options };
    const scene =
      sceneJsonOrNull === null || sceneJsonOrNull === undefined
        ? null
        : typeof sceneJsonOrNull === 'string'
          ? sceneJsonOrNull
          : JSON.stringify(sceneJsonOrNull);
    const t0 = performance.now();
    let r;
    let scheduleInfo = null;
    if (opts.llm && opts.llm.url) {
      const s = await scheduleWithLlm(m, {
        story: String(storyText),
        sceneJson: scene,
        url: opts.llm.url,
        model: opts.llm.model || 'default',
        apiKey: opts.llm.apiKey || '',
      });
      if (!s.ok) throw new Error(`s2m: schedule: ${s.error}`);
      scheduleInfo = { llm: s.llm, warnings: s.schedule.warnings ?? [] };
      r = m.generateSchedule(JSON.stringify({ actions: s.schedule.actions }), scene, opts.seed, opts.blend);
    } else {
      r = m.generate(String(storyText), scene, opts.seed, opts.blend);
    }
    if (!r.ok) throw new Error(`s2m: generate: ${r.error}`);
    const result = {
      frameCount: r.frameCount,
      fps: r.fps,
      ms: r.ms,
      report: JSON.parse(r.report),
    };
    if (scheduleInfo) result.schedule = scheduleInfo;
    last = {
      result,
      scene: scene ?? defaultSceneText,
      skeleton: m.skeleton(),
      rotations: m.frameRotations(),
      translations: m.frameTranslations(),
      wallMs: performance.now() - t0,
    };
    view?.show(last);
    if (view && api.timing.firstMotionAt === null) api.timing.firstMotionAt = performance.now();
    return result;
  }

  const api = {
    ready,
    timing: { fetchedAt: null, lexiconMs: null, databaseMs: null, readyAt: null, firstMotionAt: null },
    version: () => need().version(),
    bvhInfo: (text) => need().bvhInfo(String(text)),
    generate,
    hipPositions: () => {
      if (!last) return [];
      if (!view) throw new Error('s2m: no view: hipPositions() reads the rendered skeleton');
      return view.hipPositions();
    },
    bvh: () => need().bvh(),
    glb: () => need().glb(),
    loadGlb: async (bytes) => {
      const { GLTFLoader } = await import('three/examples/jsm/loaders/GLTFLoader.js');
      const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
      const buffer = u8.buffer.slice(u8.byteOffset, u8.byteOffset + u8.byteLength);
      const gltf = await new GLTFLoader().parseAsync(buffer, '');
      return {
        animations: gltf.animations.map((a) => ({
          name: a.name,
          duration: a.duration,
          tracks: a.tracks.length,
          times: a.tracks[0]?.times.length ?? 0,
        })),
        nodes: gltf.parser.json.nodes?.length ?? 0,
      };
    },
    module: () => need(),
    last: () => last,
    // For the page (main.js): the view and the settings generate() uses.
    attachView: (v) => {
      view = v;
    },
    useSettings: (fn) => {
      settings = fn;
    },
  };
  target.s2m = api;
  return api;
}
