// bench/nn_compare.sh's last step: the JSON array on stdout, one object per (model, passes), from
// what the runs left in OUT_DIR:
//   context.json                     when, where and how busy the machine was; rounds, runs per round
//   roundK/bench_nn.json             Google Benchmark's JSON of build-nnbench-native/bench/bench_nn
//   roundK/ours-native.json          pmt_bench (native): single runs (a cross-check), multiply-adds
//   roundK/RUNTIME.json, RUNTIME_M_rP.f32   run_node.mjs (ort-node, ours-wasm, ort-web) and
//                                    run_chromium.mjs (ours-wasm-chromium, ort-web-chromium)
//   node bench/nn/report.mjs OUT_DIR           the report
//   node bench/nn/report.mjs DIR --check       only the outputs of the runtimes in DIR (one round's
//                                              layout), against torch's: the check before timing
// A time is the median of every round's runs together (bench_nn: of its repetitions' means).
// Exits 1 when an output of ours and one of onnxruntime, or any and torch's, differ by more than
// 1e-3 anywhere, in any round.
import { existsSync, readdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { maxAbsDiff, median } from './common.mjs';

const TOLERANCE = 1e-3;
const [outDir, flag] = process.argv.slice(2);
const checkOnly = flag === '--check';
const readJson = (dir, name) => JSON.parse(readFileSync(join(dir, name), 'utf8'));

// runtime name in the files -> the key in the report
const OURS = { 'ours-native': 'ours_native', 'ours-wasm': 'ours_wasm', 'ours-wasm-chromium': 'ours_wasm_chromium' };
const ORT = { 'ort-node': 'ort_native', 'ort-web': 'ort_web', 'ort-web-chromium': 'ort_web_chromium' };
const KEY = { ...OURS, ...ORT };

/** One round's folder: {runtime: {json, find(model, p), y(model, p)}}. */
function readRound(dir) {
  const round = {};
  for (const r of Object.keys(KEY)) {
    if (!existsSync(join(dir, `${r}.json`))) continue;
    const json = readJson(dir, `${r}.json`);
    round[r] = {
      json,
      find: (model, p) => json.results.find((x) => x.model === model && x.passes === p),
      y: (model, p) => {
        const f = join(dir, `${r}_${model}_r${p}.f32`);
        if (!existsSync(f)) return null;
        const b = readFileSync(f);
        return new Float32Array(b.buffer.slice(b.byteOffset, b.byteOffset + b.byteLength));
      },
    };
  }
  if (existsSync(join(dir, 'bench_nn.json'))) round.bench_nn = readJson(dir, 'bench_nn.json');
  return round;
}

const rounds = checkOnly
  ? [readRound(outDir)]
  : readdirSync(outDir).filter((d) => /^round\d+$/.test(d)).sort((a, b) => a.slice(5) - b.slice(5)).map((d) => readRound(join(outDir, d)));
if (rounds.length === 0) throw new Error(`no round*/ in ${outDir}`);
const configs = [];
for (const round of rounds)
  for (const r of Object.keys(KEY).filter((k) => round[k]))
    for (const x of round[r].json.results)
      if (!configs.some((c) => c.model === x.model && c.passes === x.passes)) configs.push({ model: x.model, passes: x.passes });

const bad = [];
const worse = (m, d) => (d <= m ? m : d);  // NaN wins
/** Max abs differences over the rounds: ours vs onnxruntime pairwise, and each runtime vs torch. */
function diffsOf(model, p) {
  let oursVsOrt = 0;
  const pairs = {}, vsTorch = {};
  for (const round of rounds) {
    const ys = Object.fromEntries(Object.keys(KEY).filter((r) => round[r]).map((r) => [r, round[r].y(model, p)]).filter(([, y]) => y));
    for (const o of Object.keys(OURS).filter((r) => ys[r]))
      for (const t of Object.keys(ORT).filter((r) => ys[r])) {
        const k = `${OURS[o]}_vs_${ORT[t]}`, d = maxAbsDiff(ys[o], ys[t]);
        pairs[k] = worse(pairs[k] ?? 0, d);
        oursVsOrt = worse(oursVsOrt, d);
      }
    for (const r of Object.keys(KEY).filter((k) => round[k])) {
      const d = round[r].find(model, p)?.diff_vs_torch;
      if (d !== undefined) vsTorch[KEY[r]] = worse(vsTorch[KEY[r]] ?? 0, d);
    }
  }
  for (const [k, d] of [...Object.entries(pairs), ...Object.entries(vsTorch).map(([k, d]) => [`${k}_vs_torch`, d])])
    if (!(d <= TOLERANCE)) bad.push(`${model} r${p}: ${k} max abs diff ${d}`);
  return { oursVsOrt, pairs, vsTorch };
}

if (checkOnly) {
  for (const { model, passes } of configs) {
    const { vsTorch } = diffsOf(model, passes);
    console.error(`  check ${model} r${passes}: ${Object.entries(vsTorch).map(([k, d]) => `${k} vs torch ${d.toExponential(2)}`).join(', ')}`);
  }
} else {
  const context = readJson(outDir, 'context.json');
  const toMs = (v, unit) => v / { ns: 1e6, us: 1e3, ms: 1, s: 1e-3 }[unit];
  const r3 = (v) => (v === null || v === undefined ? null : Math.round(v * 1000) / 1000);
  const out = [];
  for (const { model, passes } of configs) {
    const o = { model, passes, tokens: 81, batch: 1, threads: 1 };
    // bench_nn: its repetitions (each the mean over its iterations), every round.
    const reps = rounds.flatMap((round) =>
      (round.bench_nn?.benchmarks ?? []).filter((b) => b.run_name === `pmt/${model}/r${passes}` && b.run_type === 'iteration'));
    const pooled = (r) => rounds.flatMap((round) => round[r]?.find(model, passes)?.times ?? []);
    const ms = { ours_native: reps.length ? median(reps.map((b) => toMs(b.real_time, b.time_unit))) : null };
    for (const r of Object.keys(KEY).filter((k) => k !== 'ours-native')) {
      const t = pooled(r);
      ms[KEY[r]] = t.length ? median(t) : null;
    }
    for (const k of ['ours_native', 'ort_native', 'ours_wasm', 'ort_web', 'ours_wasm_chromium', 'ort_web_chromium'])
      o[`${k}_ms`] = r3(ms[k]);
    const multiplyAdds = rounds[0]['ours-native']?.find(model, passes)?.multiply_adds ?? rounds[0]['ours-wasm']?.find(model, passes)?.multiply_adds;
    o.gflops = Object.fromEntries(
      ['ours_native', 'ort_native', 'ours_wasm', 'ort_web', 'ours_wasm_chromium', 'ort_web_chromium'].map((k) => [
        k, ms[k] ? Math.round(((2 * multiplyAdds * passes) / (ms[k] * 1e-3) / 1e9) * 100) / 100 : null]));
    const ratio = (a, b) => (a && b ? Math.round((a / b) * 1000) / 1000 : null);
    o.ratio_native = ratio(ms.ours_native, ms.ort_native);
    o.ratio_wasm = ratio(ms.ours_wasm, ms.ort_web);
    o.ratio_chromium = ratio(ms.ours_wasm_chromium, ms.ort_web_chromium);
    const d = diffsOf(model, passes);
    o.max_abs_diff_vs_ort = d.oursVsOrt;
    o.max_abs_diff = d.pairs;
    o.max_abs_diff_vs_torch = d.vsTorch;
    o.multiply_adds_per_pass = multiplyAdds;
    // Each round's median, to show the spread between rounds (fresh processes).
    o.round_medians_ms = { ours_native: rounds.map((round) => {
      const rr = (round.bench_nn?.benchmarks ?? []).filter((b) => b.run_name === `pmt/${model}/r${passes}` && b.run_type === 'iteration');
      return rr.length ? r3(median(rr.map((b) => toMs(b.real_time, b.time_unit)))) : null;
    }) };
    for (const r of Object.keys(KEY).filter((k) => k !== 'ours-native'))
      o.round_medians_ms[KEY[r]] = rounds.map((round) => r3(round[r]?.find(model, passes)?.ms));
    const single = pooled('ours-native');
    o.ours_native_single_runs_ms = single.length ? r3(median(single)) : null;  // pmt_bench: a cross-check of bench_nn
    o.timing = {
      ours_native: `bench_nn (Google Benchmark): median of ${reps.length} repetitions (${context.rounds} rounds of ` +
        `${context.runs_per_round}), each the mean of the iterations that fill ${context.gb_min_time} s ` +
        `(${[...new Set(reps.map((b) => b.iterations))].join('/')}), after ${context.gb_warmup} s of warm-up`,
      others: `median of ${pooled('ours-wasm').length} single runs (${context.rounds} rounds of ${context.runs_per_round}, ` +
        `each in a fresh process or page after the warm-up runs in warmup_runs)`,
    };
    o.warmup_runs = Object.fromEntries(Object.keys(KEY).filter((k) => k !== 'ours-native')
      .map((r) => [KEY[r], rounds.map((round) => round[r]?.find(model, passes)?.warmup ?? null)]));
    const first = rounds[0];
    o.versions = { onnxruntime_node: first['ort-node']?.json.ort_version ?? null, onnxruntime_web: first['ort-web']?.json.ort_version ?? null,
                   node: first['ort-node']?.json.node ?? null, chromium: first['ours-wasm-chromium']?.json.chromium ?? null };
    o.machine = context;
    out.push(o);
  }
  console.log(JSON.stringify(out, null, 1));
}
if (bad.length) {
  console.error(`nn_compare: outputs disagree (tolerance ${TOLERANCE}):\n  ${bad.join('\n  ')}`);
  process.exit(1);
}
