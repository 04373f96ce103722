// Both wasm runtimes of bench/nn_compare.sh in headless Chromium (Debian's /usr/bin/chromium, through
// playwright-core, the flags of tests/browser/harness.mjs), single-threaded, no COOP/COEP:
//   node bench/nn/run_chromium.mjs WWW_DIR OUT_DIR
// WWW_DIR holds page.html (as index.html), common.mjs, pmt_bench.mjs/.wasm, ort/ (onnxruntime-web's
// dist/) and nn/ (build/nn); nn_compare.sh makes it. A fresh page for each runtime. Writes
// OUT_DIR/ours-wasm-chromium.json, OUT_DIR/ort-web-chromium.json and their outputs (*.f32), as
// run_node.mjs does. Environment: NN_MODELS, NN_PASSES, NN_WARMUP, NN_WARMUP_MS, NN_RUNS as run_node.mjs.
import { writeFile, mkdir } from 'node:fs/promises';
import { join } from 'node:path';
import { chromium } from 'playwright-core';
import { CHROMIUM, CHROMIUM_ARGS, serveStatic } from '../../tests/browser/harness.mjs';

const [www, outDir] = process.argv.slice(2);
if (!www || !outDir) {
  console.error('usage: node run_chromium.mjs WWW_DIR OUT_DIR');
  process.exit(2);
}
const params = {
  models: (process.env.NN_MODELS ?? 'd256_l6,d128_l4').split(','),
  passes: (process.env.NN_PASSES ?? '1,3').split(',').map(Number),
  warmup: Number(process.env.NN_WARMUP ?? 10),
  warmupMs: Number(process.env.NN_WARMUP_MS ?? 2000),
  runs: Number(process.env.NN_RUNS ?? 17),
};

const server = await serveStatic(www);
const browser = await chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS, timeout: 60_000 });
let failed = false;
try {
  await mkdir(outDir, { recursive: true });
  for (const [runtime, name] of [['ours', 'ours-wasm-chromium'], ['ort', 'ort-web-chromium']]) {
    const page = await browser.newPage();
    const errors = [];
    page.on('console', (m) => (m.type() === 'error' ? errors.push(m.text()) : console.error(`  [chromium] ${m.text()}`)));
    page.on('pageerror', (e) => errors.push(String(e?.stack ?? e)));
    await page.goto(server.url, { waitUntil: 'load' });
    await page.waitForFunction(() => window.benchReady === true, null, { timeout: 60_000 });
    const out = await page.evaluate((p) => window.runBench(p), { runtime, ...params });
    await page.close();
    if (errors.length) throw new Error(`${name}: ${errors.join('; ')}`);
    for (const r of out.results) {
      await writeFile(join(outDir, `${name}_${r.model}_r${r.passes}.f32`), Buffer.from(new Float32Array(r.y).buffer));
      delete r.y;
    }
    const { results, ...info } = out;
    await writeFile(join(outDir, `${name}.json`),
                    JSON.stringify({ runtime: name, chromium: browser.version(), ...info, results }, null, 1));
  }
} catch (e) {
  console.error(`run_chromium: ${e?.stack ?? e}`);
  failed = true;
} finally {
  await browser.close();
  await server.close();
}
process.exit(failed ? 1 : 0);
