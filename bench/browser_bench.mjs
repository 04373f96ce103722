// node bench/browser_bench.mjs [--runs N] [--network-runs N] [--s2m PATH]
// The in-browser benchmark (scripts/bench-browser.sh builds what it needs and runs it): the web demo
// (web_demo/dist/, served on 127.0.0.1) in Debian's headless Chromium, single-threaded, nothing
// fetched from elsewhere. Prints one JSON object on stdout (progress on stderr):
//
//   page               when the page's load event fired, when window.s2m.ready resolved and when the
//                      first motion (the default story, made by the page itself) was on screen, ms
//                      since navigation began; first_motion_after_load_ms is the issue's "moving within
//                      2 s of the page having loaded"
//   story              the built-in story, generated N times (after one warm-up) per blending choice
//                      through window.s2m.generate(story, null, {blend}): the module's generation time
//                      (`ms`: schedule + path + retrieval + transitions, the number the page shows)
//                      and the wall time including drawing the result, medians and all runs
//   network            the transition network (data/pmt.safetensors and data/pmt.onnx: the same
//                      weights) on the same inputs: every transition window of the built-in story,
//                      each at its own length, our WASM kernels (PmtGeneration.timeNetwork: the
//                      forward pass alone) against onnxruntime-web's wasm backend (one thread, SIMD;
//                      session.run), the median of N runs per window summed over the windows;
//                      ratio = ours / onnxruntime-web (below 1: ours faster); the largest output
//                      difference between the two
//   native             the same story with the program (`s2m generate --quiet`, one thread): the
//                      report's timing_ms.total less its write (file output, which the page does
//                      not do), medians of N runs per blending choice; and browser_vs_native, the
//                      ratio of the browser's median to it (the bar: at most 3)
//   load               the CPUs' busy share during the run (from /proc/stat): a loaded machine slows
//                      every number
import assert from 'node:assert/strict';
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, statSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { DIST, ROOT, fixtureText, launchBrowser, openDemo, serveStatic } from '../tests/browser/harness.mjs';

const arg = (name, fallback) => {
  const i = process.argv.indexOf(name);
  return i > 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
};
const RUNS = Number(arg('--runs', 7));
const NETWORK_RUNS = Number(arg('--network-runs', 5));
const S2M = arg('--s2m', process.env.S2M ?? join(ROOT, 'build', 'bin', 's2m'));
const BLENDS = ['inertial', 'pmt', 'pmt-ort'];
const log = (s) => console.error(`browser_bench: ${s}`);
const median = (v) => {
  const s = [...v].sort((a, b) => a - b);
  return s.length % 2 ? s[s.length >> 1] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};
const round = (x, d = 1) => Number(x.toFixed(d));

function cpuTimes() {
  const f = readFileSync('/proc/stat', 'utf8').split('\n')[0].trim().split(/\s+/).slice(1).map(Number);
  const idle = f[3] + (f[4] ?? 0);
  return { idle, total: f.reduce((a, b) => a + b, 0) };
}
const busySince = (a) => {
  const b = cpuTimes();
  return round((100 * (1 - (b.idle - a.idle) / Math.max(1, b.total - a.total))), 0);
};

const story = JSON.parse(fixtureText('stories/01-default-story.json')).story;
try {
  statSync(join(DIST, 'index.html'));
} catch {
  throw new Error(`${join(DIST, 'index.html')} is missing: run scripts/bench-browser.sh (or npm --prefix web_demo run build)`);
}
const cpu0 = cpuTimes();
const server = await serveStatic(DIST);
const browser = await launchBrowser();
const out = { chromium: browser.context.browser()?.version() ?? null, runs: RUNS, network_runs: NETWORK_RUNS };
try {
  const { page, errors } = await openDemo(browser.context, server.url);
  await page.waitForFunction(() => window.s2m.timing.firstMotionAt !== null, null, { timeout: 60_000 });
  out.page = await page.evaluate(() => {
    const nav = performance.getEntriesByType('navigation')[0];
    const t = window.s2m.timing;
    return {
      load_event_ms: Math.round(nav.loadEventEnd),
      ready_ms: Math.round(t.readyAt),
      first_motion_ms: Math.round(t.firstMotionAt),
      first_motion_after_load_ms: Math.round(t.firstMotionAt - nav.loadEventEnd),
      database_load_ms: Math.round(t.databaseMs),
      network_load_ms: Math.round(t.networkMs),
    };
  });
  log(`page: first motion ${out.page.first_motion_after_load_ms} ms after the load event`);
  await page.evaluate(() => window.s2m.ortReady.then(() => true));

  out.story = {};
  for (const blend of BLENDS) {
    const r = await page.evaluate(
      async ([text, b, runs]) => {
        const ms = [], wall = [], network = [];
        let frames = 0, transitions = 0;
        for (let i = 0; i <= runs; ++i) {
          const t0 = performance.now();
          const res = await window.s2m.generate(text, null, { blend: b });
          const w = performance.now() - t0;
          if (i === 0) continue;   // warm-up
          ms.push(res.ms);
          wall.push(w);
          network.push(res.report.timing_ms.blend);
          frames = res.frameCount;
          transitions = res.report.segments.filter((s) => s.source === 'transition').length;
        }
        return { ms, wall, network, frames, transitions };
      },
      [story, blend, RUNS],
    );
    out.story[blend] = {
      frames: r.frames,
      transitions: r.transitions,
      generation_ms: round(median(r.ms)),
      wall_ms: round(median(r.wall)),
      transitions_ms: round(median(r.network)),
      generation_runs_ms: r.ms.map((x) => round(x)),
    };
    log(`story, ${blend}: ${out.story[blend].generation_ms} ms (median of ${RUNS})`);
  }

  out.network = await page.evaluate(
    async ([text, runs]) => {
      const m = window.s2m.module();
      const o = await window.s2m.ortReady;
      const b = m.beginGeneration(text, null, { seed: 0, tokens: 0 });
      if (!b.ok) throw new Error(b.error);
      const g = b.generation;
      const med = (v) => [...v].sort((x, y) => x - y)[v.length >> 1];
      let ours = 0, ort = 0, windows = 0, maxDiff = 0, tokens = 0;
      const lengths = [];
      try {
        for (;;) {
          const s = g.step();
          if (!s.ok) throw new Error(s.error);
          if (s.done) break;
          for (const q of s.requests) {
            const ref = g.reference(q.id);
            ours += med(g.timeNetwork(q.id, runs));
            const feeds = {
              x: new o.ort.Tensor('float32', q.x, [1, q.padded, o.inputWidth]),
              kd: new o.ort.Tensor('float32', q.kd, [1, q.padded, 2]),
              masks: new o.ort.Tensor('float32', q.masks, [o.passes, 1, q.padded, q.padded]),
            };
            const times = [];
            let y = null;
            for (let i = 0; i < runs; ++i) {
              const t0 = performance.now();
              y = (await o.session.run(feeds)).y.data;
              times.push(performance.now() - t0);
            }
            ort += med(times);
            for (let i = 0; i < ref.length; ++i) maxDiff = Math.max(maxDiff, Math.abs(y[i] - ref[i]));
            const c = g.complete(q.id, ref);
            if (!c.ok) throw new Error(c.error);
            windows += 1;
            tokens += q.tokens;
            lengths.push(q.length);
          }
        }
      } finally {
        g.delete();
      }
      return { windows, tokens, lengths, ours, ort, maxDiff, passes: o.passes, dynamic: o.tokens === 0 };
    },
    [story, NETWORK_RUNS],
  );
  out.network = {
    windows: out.network.windows,
    mean_tokens: round(out.network.tokens / Math.max(1, out.network.windows)),
    transition_frames: { min: Math.min(...out.network.lengths), max: Math.max(...out.network.lengths) },
    passes: out.network.passes,
    onnx_token_axis: out.network.dynamic ? 'dynamic' : 'fixed (padded)',
    ours_wasm_ms: round(out.network.ours),
    ort_web_ms: round(out.network.ort),
    ratio: round(out.network.ours / out.network.ort, 2),
    max_output_difference: Number(out.network.maxDiff.toExponential(2)),
  };
  assert.ok(out.network.max_output_difference < 1e-3, `our kernels and onnxruntime-web differ by ${out.network.max_output_difference}`);
  log(`network: ours ${out.network.ours_wasm_ms} ms, onnxruntime-web ${out.network.ort_web_ms} ms over ${out.network.windows} windows`);
  if (errors.length) throw new Error(`the page logged errors:\n  ${errors.join('\n  ')}`);
} finally {
  await browser.close();
  await server.close();
}
out.load = { browser_busy_percent: busySince(cpu0) };

// Native: the program on the same story, one thread.
try {
  statSync(S2M);
  const dir = mkdtempSync(join(tmpdir(), 's2m-bench-'));
  const cpu1 = cpuTimes();
  out.native = {};
  try {
    for (const blend of ['inertial', 'pmt']) {
      const gen = [];
      for (let i = 0; i <= RUNS; ++i) {
        execFileSync(S2M, ['generate', '--quiet', '--blend', blend, '--out', join(dir, 'out.bvh')], { stdio: ['ignore', 'ignore', 'inherit'] });
        const t = JSON.parse(readFileSync(join(dir, 'out.report.json'), 'utf8')).timing_ms;
        if (i > 0) gen.push(t.total - t.write);
      }
      out.native[blend] = { generation_ms: round(median(gen)), generation_runs_ms: gen.map((x) => round(x)) };
    }
  } finally {
    rmSync(dir, { recursive: true, force: true });
  }
  out.load.native_busy_percent = busySince(cpu1);
  out.browser_vs_native = {
    inertial: round(out.story.inertial.generation_ms / out.native.inertial.generation_ms, 2),
    pmt: round(out.story.pmt.generation_ms / out.native.pmt.generation_ms, 2),
    'pmt-ort': round(out.story['pmt-ort'].generation_ms / out.native.pmt.generation_ms, 2),
  };
  log(`native: inertial ${out.native.inertial.generation_ms} ms, pmt ${out.native.pmt.generation_ms} ms`);
} catch (e) {
  if (e.code !== 'ENOENT') throw e;
  log(`${S2M} not found: no native comparison (scripts/bench-browser.sh builds it)`);
  out.native = null;
}
console.log(JSON.stringify(out, null, 1));
