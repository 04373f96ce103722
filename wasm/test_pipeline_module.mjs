// node wasm/test_pipeline_module.mjs BUILD/wasm/s2m_wasm.mjs REPO
// The pipeline in the embind module under node: the built-in story on the built-in scene with the
// built-in database, as `s2m generate` makes it: the report's segments tile every frame, the frames
// and the Hips are there, the BVH and GLB exports are whole, and bad input is an {ok: false} answer.
// Then the transition network (data/pmt.safetensors): blend "pmt" on our kernels (generate), and
// stepwise (beginGeneration) with the network outside: our kernels answering through reference()
// give the same motion and report bit for bit; onnxruntime-web (web_demo/node_modules, when
// installed) running data/pmt.onnx (its token axis dynamic) on inputs padded to 81 tokens gives the
// real tokens' outputs of our kernels (the padding changes nothing), and on each window at its own
// length (tokens 0, as the page runs it) the same outputs and the same motion within float tolerance.
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import assert from 'node:assert/strict';

const [modulePath, repo] = process.argv.slice(2);
const { default: createS2M } = await import(pathToFileURL(modulePath).href);
const m = await createS2M({ wasmBinary: readFileSync(join(dirname(modulePath), 's2m_wasm.wasm')) });

assert.equal(m.generate('She walked to the lake.', null, 0, 'inertial').ok, false);   // nothing loaded yet
assert.equal(m.loadLexicon(readFileSync(join(repo, 'data/lexicon.s2mlex'))).ok, true);
const db = m.loadDatabase(readFileSync(join(repo, 'data/default.s2mdb')));
assert.equal(db.ok, true, db.error);
assert.equal(m.loadDatabase(new Uint8Array([1, 2, 3])).ok, false);          // a corrupt database is refused
assert.equal(m.loadDatabase(readFileSync(join(repo, 'data/default.s2mdb'))).ok, true);

const story = JSON.parse(readFileSync(join(repo, 'tests/fixtures/stories/01-default-story.json'), 'utf8')).story;
const t0 = performance.now();
const r = m.generate(story, null, 0, 'inertial');
const ms = performance.now() - t0;
assert.equal(r.ok, true, r.error);
const rep = JSON.parse(r.report);
assert.equal(rep.frame_count, r.frameCount);
assert.equal(rep.actions.length, 8);
const seg = rep.segments;
assert.equal(seg[0].start_frame, 0);
assert.equal(seg.at(-1).end_frame, r.frameCount);
for (let i = 1; i < seg.length; ++i) assert.equal(seg[i - 1].end_frame, seg[i].start_frame);
assert.equal(rep.planned_trajectory.length, r.frameCount);
assert.ok(rep.arrivals.every((a) => a.reached), JSON.stringify(rep.arrivals));

const sk = m.skeleton();
const joints = sk.names.length;
assert.equal(m.frameRotations().length, r.frameCount * joints * 4);
assert.equal(m.frameTranslations().length, r.frameCount * joints * 3);
const hips = m.hipPositions();
assert.equal(hips.length, r.frameCount * 2);
let err = 0;
for (let f = 0; f < r.frameCount; ++f)
  err += Math.hypot(hips[2 * f] - rep.planned_trajectory[f][0], hips[2 * f + 1] - rep.planned_trajectory[f][1]);
assert.ok(err / r.frameCount < 0.3, `Hips follow the planned trajectory: ${err / r.frameCount} m`);

const bvh = m.bvh();
assert.match(bvh, new RegExp(`Frames: ${r.frameCount}\\n`));
const glb = m.glb();
assert.equal(new TextDecoder().decode(glb.slice(0, 4)), 'glTF');
assert.equal(new DataView(glb.buffer).getUint32(8, true), glb.length);

// A ready schedule, slerp transitions, and errors that name their place.
const s = m.generateSchedule('{"actions": [{"text": "walk", "location": "fountain"}, {"text": "bow"}]}', null, 1, 'slerp');
assert.equal(s.ok, true, s.error);
assert.ok(JSON.parse(s.report).segments.some((x) => x.source === 'transition'));
const bad = m.generateSchedule('{"actions": [{"text": "walk", "location": "the moon"}]}', null, 0, 'inertial');
assert.equal(bad.ok, false);
assert.match(bad.error, /^schedule\.json: \/actions\/0\/location: /);
assert.equal(m.generate('', null, 0, 'inertial').ok, false);
assert.match(m.generate(story, null, 0, 'pmt').error, /^blend: /);
assert.equal(m.generate(story, null, 0, 'inertial').ok, true);   // still usable

console.log(`s2m_wasm generate under node: ${r.frameCount} frames (${(r.frameCount / r.fps).toFixed(1)} s) in ${ms.toFixed(0)} ms ` +
            `(pipeline ${r.ms.toFixed(0)} ms), ${joints} joints, GLB ${glb.length} bytes`);

// ---- The transition network.
const net = m.loadTransitionNetwork(readFileSync(join(repo, 'data/pmt.safetensors')));
assert.equal(net.ok, true, net.error);
assert.equal(m.loadTransitionNetwork(new Uint8Array([1, 2, 3])).ok, false);   // a corrupt file is refused
assert.equal(m.generate(story, null, 0, 'pmt').ok, true, 'the good network stays loaded');
assert.equal(net.tokens, net.context + net.maxTransition + 1);
assert.equal(net.inputWidth, net.stateWidth + 1);

const withoutTiming = (report) => {
  const j = JSON.parse(report);
  delete j.timing_ms;
  return j;
};
// Numbers within tol (absolute), everything else equal; the path of the first difference.
function near(a, b, tol, at = '') {
  if (typeof a === 'number' && typeof b === 'number') {
    if (Math.abs(a - b) > tol) throw new Error(`${at}: ${a} vs ${b}`);
    return;
  }
  if (Array.isArray(a) || (a && typeof a === 'object')) {
    assert.equal(typeof b, 'object', at);
    const keys = Object.keys(a);
    assert.deepEqual(keys, Object.keys(b), at);
    for (const k of keys) near(a[k], b[k], tol, `${at}/${k}`);
    return;
  }
  assert.equal(a, b, at);
}

const t1 = performance.now();
const p = m.generate(story, null, 0, 'pmt');
const syncMs = performance.now() - t1;
assert.equal(p.ok, true, p.error);
const pRep = JSON.parse(p.report);
assert.equal(pRep.blend, 'pmt');
const trans = pRep.segments.filter((x) => x.source === 'transition');
assert.ok(trans.length > 0, 'pmt made no transition');
assert.ok(trans.every((x) => x.method === 'pmt'), JSON.stringify(trans[0]));
const pHips = m.hipPositions();
const pRot = m.frameRotations();
let perr = 0;
for (let f = 0; f < p.frameCount; ++f)
  perr += Math.hypot(pHips[2 * f] - pRep.planned_trajectory[f][0], pHips[2 * f + 1] - pRep.planned_trajectory[f][1]);
assert.ok(perr / p.frameCount < 0.3, `pmt: Hips follow the planned trajectory: ${perr / p.frameCount} m`);

// Stepwise: answer(request, generation) -> y (a Float32Array, >= T x stateWidth).
async function stepwise(answer, options = { seed: 0 }) {
  const b = m.beginGeneration(story, null, options);
  assert.equal(b.ok, true, b.error);
  const g = b.generation;
  let requests = 0, maxTokens = 0, steps = 0;
  try {
    for (;;) {
      const s = g.step();
      assert.equal(s.ok, true, s.error);
      ++steps;
      if (s.done) break;
      assert.ok(s.requests.length > 0, 'a step that is not done has requests');
      for (const q of s.requests) {
        const y = await answer(q, g);
        const c = g.complete(q.id, y);
        assert.equal(c.ok, true, c.error);
        ++requests;
        maxTokens = Math.max(maxTokens, q.tokens);
      }
    }
    const r = g.result();
    assert.equal(r.ok, true, r.error);
    return { r, requests, steps, maxTokens };
  } finally {
    g.delete();
  }
}

// Our kernels as the outside network: the same motion and report as generate(), bit for bit.
const ours = await stepwise((q, g) => {
  assert.equal(q.x.length, net.tokens * net.inputWidth);
  assert.equal(q.kd.length, net.tokens * 2);
  assert.equal(q.masks.length, net.passes * net.tokens * net.tokens);
  return g.reference(q.id);
});
// One request per transition (a segment also ends where the action changes: a transition may make two).
assert.ok(ours.requests > 0 && ours.requests <= trans.length, `${ours.requests} requests, ${trans.length} transition segments`);
assert.ok(ours.steps > 1);
assert.deepEqual(withoutTiming(ours.r.report), withoutTiming(p.report));
assert.deepEqual(m.hipPositions(), pHips);
assert.deepEqual(m.frameRotations(), pRot);

// Bad answers are {ok: false}; a generation can be abandoned (delete()).
{
  const g = m.beginGeneration(story, null, { seed: 0 }).generation;
  const s = g.step();
  assert.equal(s.done, false);
  assert.match(g.complete(s.requests[0].id, new Float32Array(3)).error, /^complete: /);
  assert.match(g.complete(12345, g.reference(s.requests[0].id)).error, /not pending/);
  assert.match(g.result().error, /not done/);
  g.delete();
  const small = m.beginGeneration(story, null, { tokens: 5 }).generation;
  assert.equal(small.step().ok, false);   // windows do not fit 5 tokens
  small.delete();
}
assert.equal(m.beginGeneration('', null, {}).ok, false);

// onnxruntime-web (the page's runtime) on data/pmt.onnx, single-threaded wasm, as the outside network.
const ortPath = join(repo, 'web_demo/node_modules/onnxruntime-web/dist/ort.node.min.mjs');
let ortLine = 'onnxruntime-web not installed (npm --prefix web_demo ci): skipped';
if (existsSync(ortPath)) {
  const ort = await import(pathToFileURL(ortPath).href);
  ort.env.wasm.numThreads = 1;
  const session = await ort.InferenceSession.create(readFileSync(join(repo, 'data/pmt.onnx')), { executionProviders: ['wasm'] });
  const shape = Object.fromEntries(session.inputMetadata.map((i) => [i.name, i.shape]));
  assert.equal(typeof shape.x[1], 'string', `data/pmt.onnx's token axis is dynamic (found ${shape.x[1]})`);
  const P = shape.masks[0];
  assert.equal(P, net.passes, 'the graph takes one mask per pass');
  let maxDiff = 0, maxRef = 0, ortMs = 0, unpaddedDiff = 0;
  const ortRun = async (q) => {
    const t = performance.now();
    const n = q.padded;
    const out = await session.run({
      x: new ort.Tensor('float32', q.x, [1, n, net.inputWidth]),
      kd: new ort.Tensor('float32', q.kd, [1, n, 2]),
      masks: new ort.Tensor('float32', q.masks, [P, 1, n, n]),
    });
    ortMs += performance.now() - t;
    return out.y.data;
  };
  const compare = (y, ref) => {
    for (let i = 0; i < ref.length; ++i) {
      maxDiff = Math.max(maxDiff, Math.abs(y[i] - ref[i]));
      maxRef = Math.max(maxRef, Math.abs(ref[i]));
    }
  };
  // Padded to the network's 81 tokens (what a graph of a fixed size needs): the masks hide the padding.
  const T = net.tokens;
  await stepwise(async (q, g) => {
    assert.equal(q.padded, T);
    const y = await ortRun(q);
    compare(y, g.reference(q.id));
    if (unpaddedDiff === 0 && q.tokens < T) {
      // Without hiding the padded keys the outputs would change: the masks are what keeps them equal.
      const ref = g.reference(q.id);
      const open = new Float32Array(q.masks);
      for (let s = 0; s < P; ++s)
        for (let i = 0; i < T; ++i) for (let j = q.tokens; j < T; ++j) open[(s * T + i) * T + j] = 0;
      const y2 = await ortRun({ ...q, masks: open });
      for (let i = 0; i < ref.length; ++i) unpaddedDiff = Math.max(unpaddedDiff, Math.abs(y2[i] - ref[i]));
    }
    return y;
  }, { seed: 0, tokens: T });
  assert.ok(unpaddedDiff > 10 * maxDiff, `padded keys left visible should change the outputs (${unpaddedDiff} vs ${maxDiff})`);
  // Unpadded (tokens 0: each window at its own length), as the page runs the dynamic graph.
  ortMs = 0;
  let timed = null;
  const viaOrt = await stepwise(async (q, g) => {
    assert.equal(q.padded, q.tokens);
    assert.equal(q.x.length, q.tokens * net.inputWidth);
    assert.equal(q.masks.length, P * q.tokens * q.tokens);
    const y = await ortRun(q);
    compare(y, g.reference(q.id));
    if (!timed) {
      timed = g.timeNetwork(q.id, 3);
      assert.equal(timed.length, 3);
      assert.ok(timed.every((t) => Number.isFinite(t) && t >= 0), `timeNetwork: ${timed}`);
    }
    return y;
  }, { seed: 0, tokens: 0 });
  assert.ok(maxDiff < 1e-3 * Math.max(1, maxRef), `onnxruntime-web vs our kernels on the real tokens: ${maxDiff} (largest value ${maxRef})`);
  near(withoutTiming(viaOrt.r.report), withoutTiming(p.report), 2e-3, 'report');
  const oHips = m.hipPositions();
  let hipDiff = 0;
  for (let i = 0; i < oHips.length; ++i) hipDiff = Math.max(hipDiff, Math.abs(oHips[i] - pHips[i]));
  assert.ok(hipDiff < 1e-3, `onnxruntime-web: Hips differ from our kernels' by up to ${hipDiff} m`);
  ortLine = `onnxruntime-web: ${viaOrt.requests} windows (<= ${viaOrt.maxTokens} tokens; also padded to ${T}), output within ${maxDiff.toExponential(2)} ` +
            `of our kernels (${unpaddedDiff.toExponential(2)} with the padding visible), Hips within ${hipDiff.toExponential(2)} m, ` +
            `generation ${viaOrt.r.ms.toFixed(0)} ms (network ${ortMs.toFixed(0)} ms)`;
}
console.log(`s2m_wasm pmt under node: ${ours.requests} transitions, generate ${syncMs.toFixed(0)} ms (report blend ${pRep.timing_ms.blend} ms); ` +
            `stepwise with our kernels identical; ${ortLine}`);
