// The page's API over the embind module, installed as window.s2m for tests and scripts
// (docs: the spec's "web demo's build and test hook"):
//
//   await window.s2m.ready        resolves once the module, the lexicon, the database and the transition
//                                 network (data/pmt.safetensors) are loaded; rejects with the load error.
//                                 onnxruntime-web and data/pmt.onnx load after it, in the background
//   await window.s2m.ortReady     resolves once onnxruntime-web's session on data/pmt.onnx is made
//   window.s2m.version()          "0.1.0"
//   window.s2m.bvhInfo(text)      {ok, joints, frames, fps, error}
//   await window.s2m.generate(storyText, sceneJsonOrNull[, {blend, seed, llm}])
//                                 -> {frameCount, fps, ms, report}: report is the parsed report object
//                                 (the spec's Report section), ms the module's generation time; the
//                                 view shows the result. sceneJsonOrNull: a scene's JSON text (or
//                                 object), null for the built-in scene. blend: the page's setting
//                                 ("inertial" by default; BLENDS lists the choices: "pmt" is the
//                                 transition network on our WASM kernels, "pmt-ort" the same network
//                                 on onnxruntime-web, stepwise); llm: {url, model, apiKey} to schedule with
//                                 an LLM (the page's endpoint field), else the rule-based scheduler.
//                                 Rejects with the module's error.
//   window.s2m.setBlend(name)     the blending generate() uses from now on (the page's setting follows);
//                                 name one of BLENDS' keys; window.s2m.blends() lists them
//   window.s2m.hipPositions()     [[x, z], ...] per frame of the last result: the Hips bone's world
//                                 position in the skeleton the page renders, each frame's pose applied
//   window.s2m.bvh()              the last result as BVH text
//   window.s2m.glb()              the last result as binary glTF (Uint8Array)
//   await window.s2m.loadGlb(bytes)  parses GLB bytes with three.js's GLTFLoader:
//                                 {animations: [{name, duration, tracks, times}]} (times: the
//                                 frame count of the first track, the time accessor's count)
//   window.s2m.module()           the embind module itself (Module.hipPositions etc.)
//   window.s2m.timing             {fetchedAt, lexiconMs, databaseMs, networkMs, readyAt, ortReadyAt,
//                                 firstMotionAt}: *At are performance.now() (ms since the page's
//                                 navigation began) when the module and data had arrived, ready
//                                 resolved, the onnxruntime-web session was made, the first motion
//                                 was shown; *Ms how long loadLexicon, loadDatabase and
//                                 loadTransitionNetwork took
import createS2M from './generated/s2m_wasm.mjs';
import wasmUrl from './generated/s2m_wasm.wasm?url';
import lexiconUrl from './generated/lexicon.s2mlex?url';
import databaseUrl from './generated/default.s2mdb?url';
import defaultSceneText from './generated/default_scene.json?raw';
import networkUrl from './generated/pmt.safetensors?url';
import onnxUrl from './generated/pmt.onnx?url';
import ortWasmUrl from 'onnxruntime-web/ort-wasm-simd-threaded.wasm?url';
import { scheduleWithLlm } from './generated/llm_fetch.mjs';

export { defaultSceneText };

/** The blending choices: the value generate() and setBlend() take -> the page's label. */
export const BLENDS = {
  inertial: 'inertialisation',
  pmt: 'network (our WASM kernels)',
  'pmt-ort': 'network (onnxruntime-web)',
  slerp: 'slerp',
  none: 'none (cuts)',
};

/**
 * onnxruntime-web's session on data/pmt.onnx: the wasm backend, single-threaded (no COOP/COEP
 * headers needed), its .wasm served by this site (nothing is fetched from elsewhere).
 * Resolves to {ort, session, tokens, passes, inputWidth}: tokens is the graph's fixed token count, or 0
 * when its token axis is dynamic (data/pmt.onnx: each window runs at its own length, unpadded).
 */
async function createOrtSession(onnxBytes) {
  const ort = await import('onnxruntime-web/wasm');
  ort.env.wasm.numThreads = 1;
  ort.env.wasm.proxy = false;
  ort.env.wasm.wasmPaths = { wasm: new URL(ortWasmUrl, document.baseURI).href };
  const session = await ort.InferenceSession.create(onnxBytes, { executionProviders: ['wasm'] });
  const shape = Object.fromEntries(session.inputMetadata.map((i) => [i.name, i.shape]));
  const tokens = typeof shape.x[1] === 'number' ? shape.x[1] : 0;
  return { ort, session, tokens, inputWidth: shape.x[2], passes: shape.masks[0] };
}

/**
 * Blend "pmt" with the network on onnxruntime-web: the module's stepwise generation
 * (Module.beginGeneration) runs the stream until transitions wait, each waiting window's inputs
 * (at its own length for a graph with a dynamic token axis; padded to a fixed graph's token count,
 * the padding hidden from attention) go through the
 * session, the outputs back with complete(); the same motion and report as blend "pmt" on our
 * kernels. Resolves to what Module.generate returns.
 */
async function generateWithOrt(m, o, story, scene, seed, schedule) {
  const b = m.beginGeneration(story, scene, { seed, schedule: schedule ?? null, tokens: o.tokens });
  if (!b.ok) return b;
  const g = b.generation;
  try {
    for (;;) {
      const s = g.step();
      if (!s.ok) return s;
      if (s.done) break;
      for (const q of s.requests) {
        const out = await o.session.run({
          x: new o.ort.Tensor('float32', q.x, [1, q.padded, o.inputWidth]),
          kd: new o.ort.Tensor('float32', q.kd, [1, q.padded, 2]),
          masks: new o.ort.Tensor('float32', q.masks, [o.passes, 1, q.padded, q.padded]),
        });
        const c = g.complete(q.id, out.y.data);
        if (!c.ok) return c;
      }
    }
    return g.result();
  } finally {
    g.delete();
  }
}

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
  let blendChoice = null;     // setBlend(): used when the page has no setting of its own
  let onBlend = null;         // the page's control, told of setBlend()
  const need = () => {
    if (!module) throw new Error('s2m: not loaded yet (await window.s2m.ready first)');
    return module;
  };

  const ready = Promise.all([
    loadModule(),
    fetchBytes(lexiconUrl, 'data/lexicon.s2mlex'),
    fetchBytes(databaseUrl, 'data/default.s2mdb'),
    fetchBytes(networkUrl, 'data/pmt.safetensors'),
  ]).then(([m, lexicon, database, network]) => {
    const t0 = performance.now();
    api.timing.fetchedAt = t0;
    const lex = m.loadLexicon(lexicon);
    if (!lex.ok) throw new Error(`s2m: loadLexicon: ${lex.error}`);
    const t1 = performance.now();
    const db = m.loadDatabase(database);
    if (!db.ok) throw new Error(`s2m: loadDatabase: ${db.error}`);
    const t2 = performance.now();
    const net = m.loadTransitionNetwork(network);
    if (!net.ok) throw new Error(`s2m: loadTransitionNetwork: ${net.error}`);
    api.timing.lexiconMs = t1 - t0;
    api.timing.databaseMs = t2 - t1;
    api.timing.networkMs = performance.now() - t2;
    module = m;
    api.timing.readyAt = performance.now();
  });
  // onnxruntime-web after the rest, in the background: the default blending does not need it.
  const ortReady = ready
    .then(() => fetchBytes(onnxUrl, 'data/pmt.onnx'))
    .then(createOrtSession)
    .then((o) => {
      api.timing.ortReadyAt = performance.now();
      return o;
    });
  ortReady.catch((e) => console.warn('s2m: onnxruntime-web is not available:', e));

  function setBlend(name) {
    if (!Object.hasOwn(BLENDS, name)) throw new Error(`s2m: unknown blending '${name}' (one of ${Object.keys(BLENDS).join(', ')})`);
    blendChoice = name;
    onBlend?.(name);
  }

  async function generate(storyText, sceneJsonOrNull = null, options = {}) {
    const m = need();
    const opts = { blend: 'inertial', seed: 0, llm: null, ...(blendChoice ? { blend: blendChoice } : {}), ...settings(), ...options };
    if (!Object.hasOwn(BLENDS, opts.blend)) throw new Error(`s2m: unknown blending '${opts.blend}'`);
    const ort = opts.blend === 'pmt-ort' ? await ortReady : null;
    const blend = ort ? 'pmt' : opts.blend;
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
      const schedule = JSON.stringify({ actions: s.schedule.actions });
      r = ort
        ? await generateWithOrt(m, ort, null, scene, opts.seed, schedule)
        : m.generateSchedule(schedule, scene, opts.seed, blend);
    } else {
      r = ort ? await generateWithOrt(m, ort, String(storyText), scene, opts.seed) : m.generate(String(storyText), scene, opts.seed, blend);
    }
    if (!r.ok) throw new Error(`s2m: generate: ${r.error}`);
    const result = {
      frameCount: r.frameCount,
      fps: r.fps,
      ms: r.ms,
      blend: opts.blend,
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
    ortReady,
    timing: {
      fetchedAt: null,
      lexiconMs: null,
      databaseMs: null,
      networkMs: null,
      readyAt: null,
      ortReadyAt: null,
      firstMotionAt: null,
    },
    version: () => need().version(),
    bvhInfo: (text) => need().bvhInfo(String(text)),
    generate,
    setBlend,
    blends: () => ({ ...BLENDS }),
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
    onBlend: (fn) => {
      onBlend = fn;
    },
  };
  target.s2m = api;
  return api;
}
