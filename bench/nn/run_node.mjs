// One runtime of bench/nn_compare.sh under node, in a process of its own:
//   node bench/nn/run_node.mjs RUNTIME NN_DIR OUT_DIR [--module build-nnbench-wasm/pmt_bench.mjs]
// RUNTIME: ours-wasm (our kernels by Emscripten), ort-web (onnxruntime-web's wasm backend, one
// thread, SIMD) or ort-node (onnxruntime-node, the CPU execution provider, one thread).
// Writes OUT_DIR/RUNTIME.json (the timings) and OUT_DIR/RUNTIME_MODEL_rP.f32 (each output y).
// Environment: NN_MODELS (d256_l6,d128_l4), NN_PASSES (1,3), NN_WARMUP (10 runs at least), NN_WARMUP_MS (and
// 2000 ms at least, then until the times settle: common.mjs), NN_RUNS (17).
import { readFile, writeFile, mkdir } from 'node:fs/promises';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { runSuite } from './common.mjs';

const [runtime, nnDir, outDir, ...rest] = process.argv.slice(2);
if (!runtime || !nnDir || !outDir) {
  console.error('usage: node run_node.mjs ours-wasm|ort-web|ort-node NN_DIR OUT_DIR [--module PATH.mjs]');
  process.exit(2);
}
const opt = (name, dflt) => {
  const i = rest.indexOf(name);
  return i >= 0 ? rest[i + 1] : dflt;
};
const models = (process.env.NN_MODELS ?? 'd256_l6,d128_l4').split(',');
const passes = (process.env.NN_PASSES ?? '1,3').split(',').map(Number);
const warmup = Number(process.env.NN_WARMUP ?? 10), runs = Number(process.env.NN_RUNS ?? 17);
const warmupMs = Number(process.env.NN_WARMUP_MS ?? 2000);
const load = async (name) => new Uint8Array(await readFile(join(nnDir, name)));
const log = (s) => console.error(`  ${s}`);

let suite = { models, passes, warmup, warmupMs, runs, load, log };
let info = {};
if (runtime === 'ours-wasm') {
  const path = resolve(opt('--module', 'build-nnbench-wasm/pmt_bench.mjs'));
  const factory = (await import(pathToFileURL(path).href)).default;
  const mod = await factory({ wasmBinary: await readFile(path.replace(/\.mjs$/, '.wasm')) });
  suite = { ...suite, runtime: 'ours', mod };
} else if (runtime === 'ort-web') {
  const ort = await import('onnxruntime-web');
  ort.env.wasm.numThreads = 1;
  ort.env.wasm.simd = true;
  ort.env.wasm.proxy = false;
  suite = { ...suite, runtime: 'ort', ort, ep: 'wasm' };
  info = { ort_version: ort.env.versions?.web ?? null };
} else if (runtime === 'ort-node') {
  const ort = (await import('onnxruntime-node')).default;
  suite = { ...suite, runtime: 'ort', ort, ep: 'cpu' };
  info = { ort_version: ort.env.versions?.node ?? null };
} else {
  console.error(`run_node: unknown runtime ${runtime}`);
  process.exit(2);
}

const results = await runSuite(suite);
await mkdir(outDir, { recursive: true });
for (const r of results) {
  await writeFile(join(outDir, `${runtime}_${r.model}_r${r.passes}.f32`), Buffer.from(r.y.buffer, r.y.byteOffset, r.y.byteLength));
  delete r.y;
}
await writeFile(join(outDir, `${runtime}.json`), JSON.stringify({ runtime, ...info, node: process.version, results }, null, 1));
