// The timing protocol of bench/nn_compare.sh, shared by node (run_node.mjs) and Chromium (page.html):
// no node-only imports here.
//
// Every runtime gets the same window: the tensors of tools/train/model.py --inputs (x [1, T, S+1],
// kd [1, T, 2], masks_rP [P, 1, T, T]); ours takes x alone (it computes kd and the masks itself, as
// the header does), onnxruntime the three graph inputs. One run = one call that turns x into y,
// inputs and outputs copied in and out as an application would: for ours x into the wasm heap, the
// forward pass, y out of it; for onnxruntime session.run(). Times are performance.now() around each
// run, warm-up runs first (see timeRuns), then the median of `runs`.

/** {tensors: {name: {shape, data: Float32Array}}, metadata} from a safetensors file's bytes (F32 only). */
export function readSafetensors(bytes) {
  const u8 = bytes instanceof Uint8Array ? bytes : new Uint8Array(bytes);
  const dv = new DataView(u8.buffer, u8.byteOffset, u8.byteLength);
  const n = Number(dv.getBigUint64(0, true));
  const header = JSON.parse(new TextDecoder().decode(u8.subarray(8, 8 + n)));
  const metadata = header.__metadata__ ?? {};
  delete header.__metadata__;
  const tensors = {};
  for (const [name, e] of Object.entries(header)) {
    if (e.dtype !== 'F32') throw new Error(`${name}: dtype ${e.dtype}, only F32 is read here`);
    const [b, end] = e.data_offsets;
    const copy = u8.slice(8 + n + b, 8 + n + end);  // aligned copy
    tensors[name] = { shape: e.shape, data: new Float32Array(copy.buffer) };
  }
  return { tensors, metadata };
}

export function median(values) {
  const s = [...values].sort((a, b) => a - b);
  const m = s.length >> 1;
  return s.length % 2 ? s[m] : 0.5 * (s[m - 1] + s[m]);
}

export function maxAbsDiff(a, b) {
  if (a.length !== b.length) throw new Error(`outputs of ${a.length} and ${b.length} floats`);
  let m = 0;
  for (let i = 0; i < a.length; ++i) {
    const d = Math.abs(a[i] - b[i]);
    if (!(d <= m)) m = d;  // NaN propagates
  }
  return m;
}

/**
 * Times `run` (async or not) after a warm-up long enough for the engines' optimising wasm tier
 * (V8 starts on Liftoff code and recompiles hot functions with TurboFan in the background:
 * onnxruntime-web took about 70 runs, 2 s, to settle in Chromium here): at least `warmup` calls and
 * `warmupMs` milliseconds, then on until the median of the last 10 calls is no more than 3% under
 * that of the 10 before (or `maxWarmupMs` has passed). Then `runs` timed calls.
 * Resolves to {ms (the median), times, warmup (the warm-up calls made)}.
 */
export async function timeRuns(run, { warmup, warmupMs = 0, maxWarmupMs = 30_000, runs }) {
  const seen = [];
  for (const start = performance.now(); ; ) {
    const t0 = performance.now();
    await run();
    seen.push(performance.now() - t0);
    const elapsed = performance.now() - start;
    if (seen.length < warmup || elapsed < warmupMs || seen.length < 20) continue;
    const last = median(seen.slice(-10)), before = median(seen.slice(-20, -10));
    if (last >= 0.97 * before || elapsed > maxWarmupMs) break;
  }
  const times = [];
  for (let i = 0; i < runs; ++i) {
    const t0 = performance.now();
    await run();
    times.push(performance.now() - t0);
  }
  return { ms: median(times), times, warmup: seen.length };
}

/** Our network from an Emscripten module (pmt_bench.mjs) and a safetensors file's bytes. */
export function ourNetwork(mod, weightBytes) {
  const p = mod._malloc(weightBytes.length);
  mod.HEAPU8.set(weightBytes, p);
  const net = mod._pmt_load(p, weightBytes.length);
  mod._free(p);
  if (net < 0) throw new Error(`pmt_load: ${mod.UTF8ToString(mod._pmt_error())}`);
  const din = mod._pmt_input_width(net), dout = mod._pmt_output_width(net);
  return {
    multiplyAdds: (tokens) => mod._pmt_multiply_adds(net, tokens),
    /** A run over x (Float32Array [T x din]) with `passes`: returns () => Float32Array y [T x dout]. */
    runner(x, passes) {
      const tokens = x.length / din;
      const px = mod._malloc(x.length * 4), py = mod._malloc(tokens * dout * 4);
      return () => {
        mod.HEAPF32.set(x, px >> 2);
        if (mod._pmt_forward(net, px, tokens, py, passes) !== 0)
          throw new Error(`pmt_forward: ${mod.UTF8ToString(mod._pmt_error())}`);
        return mod.HEAPF32.slice(py >> 2, (py >> 2) + tokens * dout);
      };
    },
  };
}

export const ORT_SESSION_OPTIONS = {
  intraOpNumThreads: 1,
  interOpNumThreads: 1,
  executionMode: 'sequential',
  graphOptimizationLevel: 'all',
};

/**
 * Runs the suite on one runtime. `runtime`: 'ours' (with `mod`, an instantiated pmt_bench module) or
 * 'ort' (with `ort`, onnxruntime-node or -web, and `ep`, its execution provider). `load(name)`
 * resolves to the bytes of build/nn/NAME. Resolves to one result per (model, passes):
 * {model, passes, ms, warmup, runs, multiply_adds (ours only), diff_vs_torch, y (Float32Array)}.
 */
export async function runSuite({ runtime, mod, ort, ep, load, models, passes, warmup, warmupMs, runs, log = () => {} }) {
  const results = [];
  for (const model of models) {
    const inputs = readSafetensors(await load(`${model}_inputs.safetensors`)).tensors;
    const x = inputs.x;
    const tokens = x.shape[1];
    let net = null;
    if (runtime === 'ours') net = ourNetwork(mod, await load(`${model}.safetensors`));
    for (const p of passes) {
      const torchY = inputs[`y_r${p}`];
      if (!torchY) throw new Error(`${model}_inputs.safetensors has no y_r${p}: rerun tools/train/model.py --inputs with --passes ${p}`);
      let run, release = async () => {}, extra = {};
      if (runtime === 'ours') {
        run = net.runner(x.data, p);
        extra.multiply_adds = net.multiplyAdds(tokens);
      } else {
        const session = await ort.InferenceSession.create(await load(`${model}_r${p}.onnx`), {
          ...ORT_SESSION_OPTIONS,
          executionProviders: [ep],
        });
        const masks = inputs[`masks_r${p}`];
        const feeds = {
          x: new ort.Tensor('float32', x.data, x.shape),
          kd: new ort.Tensor('float32', inputs.kd.data, inputs.kd.shape),
          masks: new ort.Tensor('float32', masks.data, masks.shape),
        };
        const out = session.outputNames[0];
        run = async () => (await session.run(feeds))[out].data;
        release = () => session.release();
      }
      const y = await run();  // the output checked (also the first warm-up run)
      const diff = maxAbsDiff(y, torchY.data);
      log(`${runtime} ${model} r${p}: max |y - torch| = ${diff.toExponential(2)}`);
      // runs = 0: the outputs alone (nn_compare.sh's first check that the graph runs at all).
      const t = runs > 0 ? await timeRuns(run, { warmup, warmupMs, runs }) : { ms: null, times: [], warmup: 0 };
      await release();
      if (runs > 0) log(`${runtime} ${model} r${p}: ${t.ms.toFixed(3)} ms (median of ${runs}, after ${t.warmup + 1} warm-up runs)`);
      results.push({ model, passes: p, ms: t.ms, warmup: t.warmup + 1, runs, ...extra, diff_vs_torch: diff,
                    times: t.times.map((v) => Math.round(v * 1000) / 1000), y });
    }
  }
  return results;
}
