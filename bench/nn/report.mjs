// bench/nn_compare.sh's last step: the JSON array on stdout, one object per (model, passes), from
// what the runs left in OUT_DIR:
//   bench_nn.json                    Google Benchmark's JSON of build-nnbench-native/bench/bench_nn
//   ours-native.json                 pmt_bench (native) per (model, passes): per-run median, multiply-adds
//   RUNTIME.json, RUNTIME_M_rP.f32   run_node.mjs (ort-node, ours-wasm, ort-web), run_chromium.mjs
//   context.json                     when, where and how loaded the machine was
//   node bench/nn/report.mjs OUT_DIR [--check]
// Exits 1 when an output of ours and one of onnxruntime (or torch's) differ by more than 1e-3
// anywhere. --check: only the outputs of the runtimes there (the sanity check before timing).
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { maxAbsDiff } from './common.mjs';

const TOLERANCE = 1e-3;
const [outDir, flag] = process.argv.slice(2);
const checkOnly = flag === '--check';
const readJson = (name) => JSON.parse(readFileSync(join(outDir, name), 'utf8'));
const readY = (runtime, model, p) => {
  const f = join(outDir, `${runtime}_${model}_r${p}.f32`);
  if (!existsSync(f)) return null;
  const b = readFileSync(f);
  return new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
};

// runtime name in the files -> the key in the report
const OURS = { 'ours-native': 'ours_native', 'ours-wasm': 'ours_wasm', 'ours-wasm-chromium': 'ours_wasm_chromium' };
const ORT = { 'ort-node': 'ort_native', 'ort-web': 'ort_web', 'ort-web-chromium': 'ort_web_chromium' };
const runtimes = Object.keys({ ...OURS, ...ORT }).filter((r) => existsSync(join(outDir, `${r}.json`)));
const data = Object.fromEntries(runtimes.map((r) => [r, readJson(`${r}.json`)]));
const find = (r, model, p) => data[r]?.results.find((x) => x.model === model && x.passes === p);

const configs = [];
for (const r of runtimes) for (const x of data[r].results) if (!configs.some((c) => c.model === x.model && c.passes === x.passes)) configs.push({ model: x.model, passes: x.passes });

let bad = [];
const diffsOf = (model, p) => {
  const ys = Object.fromEntries(runtimes.map((r) => [r, readY(r, model, p)]).filter(([, y]) => y));
  const pairs = {};
  let oursVsOrt = 0;
  for (const o of Object.keys(OURS).filter((r) => ys[r]))
    for (const t of Object.keys(ORT).filter((r) => ys[r])) {
      const d = maxAbsDiff(ys[o], ys[t]);
      pairs[`${OURS[o]}_vs_${ORT[t]}`] = d;
      if (!(d <= oursVsOrt)) oursVsOrt = d;
    }
  const vsTorch = {};
  for (const r of runtimes) {
    const x = find(r, model, p);
    if (x?.diff_vs_torch !== undefined) vsTorch[(OURS[r] ?? ORT[r])] = x.diff_vs_torch;
  }
  for (const [k, d] of [...Object.entries(pairs), ...Object.entries(vsTorch).map(([k, d]) => [`${k}_vs_torch`, d])])
    if (!(d <= TOLERANCE)) bad.push(`${model} r${p}: ${k} max abs diff ${d}`);
  return { oursVsOrt, pairs, vsTorch };
};

if (checkOnly) {
  for (const { model, passes } of configs) {
    const { vsTorch } = diffsOf(model, passes);
    console.error(`  check ${model} r${passes}: ${Object.entries(vsTorch).map(([k, d]) => `${k} vs torch ${d.toExponential(2)}`).join(', ')}`);
  }
} else {
  const context = readJson('context.json');
  const gb = readJson('bench_nn.json');
  const gbMedian = (model, p) => gb.benchmarks.find((b) => b.run_name === `pmt/${model}/r${p}` && b.aggregate_name === 'median');
  const gbReps = gb.benchmarks.filter((b) => b.run_type === 'iteration' || b.run_type === undefined);
  const out = [];
  for (const { model, passes } of configs) {
    const o = { model, passes, tokens: 81, batch: 1, threads: 1 };
    const native = find('ours-native', model, passes);
    const multiplyAdds = native?.multiply_adds ?? find('ours-wasm', model, passes)?.multiply_adds;
    const g = gbMedian(model, passes);
    const ms = {
      ours_native: g ? (g.time_unit === 'ms' ? g.real_time : g.real_time / { ns: 1e6, us: 1e3, s: 1e-3 }[g.time_unit]) : null,
      ort_native: find('ort-node', model, passes)?.ms ?? null,
      ours_wasm: find('ours-wasm', model, passes)?.ms ?? null,
      ort_web: find('ort-web', model, passes)?.ms ?? null,
      ours_wasm_chromium: find('ours-wasm-chromium', model, passes)?.ms ?? null,
      ort_web_chromium: find('ort-web-chromium', model, passes)?.ms ?? null,
    };
    const r3 = (v) => (v === null ? null : Math.round(v * 1000) / 1000);
    for (const [k, v] of Object.entries(ms)) o[`${k}_ms`] = r3(v);
    o.gflops = Object.fromEntries(
      Object.entries(ms).map(([k, v]) => [k, v ? Math.round((2 * multiplyAdds * passes) / (v * 1e-3) / 1e9 * 100) / 100 : null]));
    const ratio = (a, b) => (a && b ? Math.round((a / b) * 1000) / 1000 : null);
    o.ratio_native = ratio(ms.ours_native, ms.ort_native);
    o.ratio_wasm = ratio(ms.ours_wasm, ms.ort_web);
    o.ratio_chromium = ratio(ms.ours_wasm_chromium, ms.ort_web_chromium);
    const d = diffsOf(model, passes);
    o.max_abs_diff_vs_ort = d.oursVsOrt;
    o.max_abs_diff = d.pairs;
    o.max_abs_diff_vs_torch = d.vsTorch;
    o.multiply_adds_per_pass = multiplyAdds;
    o.ours_native_single_run_ms = r3(native?.ms ?? null);  // pmt_bench's per-run median: a cross-check of bench_nn
    const reps = gbReps.filter((b) => b.run_name === `pmt/${model}/r${passes}`);
    o.timing = {
      ours_native: `bench_nn (Google Benchmark): median of ${reps.length || context.gb_repetitions} repetitions, each the mean of ` +
        `${reps.length ? reps[0].iterations : '?'} iterations (${context.gb_min_time} s), after ${context.gb_warmup} s of warm-up`,
      others: `median of ${find('ours-wasm', model, passes)?.runs ?? context.runs} single runs, after the warm-up runs in warmup_runs`,
    };
    o.warmup_runs = Object.fromEntries(
      runtimes.filter((r) => r !== 'ours-native').map((r) => [OURS[r] ?? ORT[r], find(r, model, passes)?.warmup ?? null]));
    o.versions = { onnxruntime_node: data['ort-node']?.ort_version ?? null, onnxruntime_web: data['ort-web']?.ort_version ?? null,
                   node: data['ort-node']?.node ?? null, chromium: data['ours-wasm-chromium']?.chromium ?? null };
    o.machine = context;
    out.push(o);
  }
  console.log(JSON.stringify(out, null, 1));
}
if (bad.length) {
  console.error(`nn_compare: outputs disagree (tolerance ${TOLERANCE}):\n  ${bad.join('\n  ')}`);
  process.exit(1);
}
