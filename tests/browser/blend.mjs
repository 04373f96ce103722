// node tests/browser/blend.mjs
// The web demo's blending choices in headless Chromium. The page's own first motion uses the default
// blending (inertialisation). Then, for each network choice, "pmt" (the transition network on our
// WASM kernels) and "pmt-ort" (the same network on onnxruntime-web, single-threaded wasm, stepwise
// through Module.beginGeneration), window.s2m.setBlend(name) + window.s2m.generate(story, null) on
// the default story: every transition segment of the report has "method": "pmt", the rendered Hips
// follow report.planned_trajectory (mean distance < 0.3 m, as generate.mjs checks), the page's
// blending setting follows setBlend; and both choices give the same rendered Hips (within 1e-3 m) and
// the same segments. The Generate button with the setting on onnxruntime-web shows the generation
// time and the choice. No console error, nothing fetched from outside the site (harness.mjs).
// Screenshot: build-browser/blend.png. Prints one JSON line: {"test": "blend", ...}: *_ms are the
// module's generation times of a second generation per choice (the first of onnxruntime-web warms
// its session up), first_*_ms those of the first.
import assert from 'node:assert/strict';
import { fixtureText, runBrowserTest } from './harness.mjs';

const story = JSON.parse(fixtureText('stories/01-default-story.json')).story;

await runBrowserTest(
  'blend',
  async ({ page }) => {
    await page.waitForFunction(() => document.querySelector('#scrub') && !document.querySelector('#scrub').disabled, null, {
      timeout: 60_000,
    });
    const first = await page.evaluate(() => ({
      blend: window.s2m.last().result.report.blend,
      select: document.querySelector('#blend').value,
      labels: [...document.querySelectorAll('#blend option')].map((o) => [o.value, o.textContent]),
    }));
    assert.equal(first.blend, 'inertial', 'the default blending is inertialisation');
    assert.equal(first.select, 'inertial');
    for (const [value, label] of [
      ['inertial', 'inertialisation'],
      ['pmt', 'network (our WASM kernels)'],
      ['pmt-ort', 'network (onnxruntime-web)'],
    ])
      assert.ok(first.labels.some(([v, l]) => v === value && l === label), `the blending setting offers ${label}: ${JSON.stringify(first.labels)}`);

    await page.evaluate(() => window.s2m.ortReady.then(() => true));
    const runs = {};
    for (const blend of ['pmt', 'pmt-ort']) {
      runs[blend] = await page.evaluate(
        async ([text, b]) => {
          window.s2m.setBlend(b);
          const t0 = performance.now();
          const one = await window.s2m.generate(text, null);
          const firstWall = performance.now() - t0;
          const t1 = performance.now();
          const res = await window.s2m.generate(text, null);
          const wall = performance.now() - t1;
          const hips = window.s2m.hipPositions();
          const traj = res.report.planned_trajectory;
          let planned = 0;
          for (let f = 0; f < hips.length; f++) planned += Math.hypot(hips[f][0] - traj[f][0], hips[f][1] - traj[f][1]);
          const transitions = res.report.segments.filter((s) => s.source === 'transition');
          return {
            select: document.querySelector('#blend').value,
            frameCount: res.frameCount,
            reportBlend: res.report.blend,
            firstMs: one.ms,
            firstWall,
            ms: res.ms,
            wall,
            networkMs: res.report.timing_ms.blend,
            hips,
            segments: res.report.segments.map((s) => [s.start_frame, s.end_frame, s.source]),
            transitions: transitions.length,
            methods: [...new Set(transitions.map((s) => s.method))],
            meanPlanned: planned / Math.max(1, hips.length),
          };
        },
        [story, blend],
      );
      const r = runs[blend];
      assert.equal(r.select, blend, "the page's blending setting follows setBlend()");
      assert.equal(r.reportBlend, 'pmt', `${blend}: report.blend`);
      assert.ok(r.transitions > 0, `${blend}: no transition segment`);
      assert.deepEqual(r.methods, ['pmt'], `${blend}: the transition segments' methods`);
      assert.equal(r.hips.length, r.frameCount);
      assert.ok(r.meanPlanned < 0.3, `${blend}: the rendered Hips are ${r.meanPlanned.toFixed(3)} m from the planned trajectory (mean)`);
    }
    const a = runs.pmt, b = runs['pmt-ort'];
    assert.deepEqual(b.segments, a.segments, 'both network choices make the same segments');
    let maxHips = 0;
    for (let f = 0; f < a.hips.length; f++) maxHips = Math.max(maxHips, Math.hypot(a.hips[f][0] - b.hips[f][0], a.hips[f][1] - b.hips[f][1]));
    assert.ok(maxHips < 1e-3, `the rendered Hips of the two network choices differ by up to ${maxHips} m`);

    // The page's own path: the setting on onnxruntime-web, the Generate button, the time shown.
    await page.selectOption('#blend', 'pmt-ort');
    await page.click('#generate');
    await page.waitForFunction(() => /onnxruntime-web/.test(document.querySelector('#gen-time').textContent) && !document.querySelector('#generate').disabled, null, {
      timeout: 120_000,
    });
    const shown = await page.textContent('#gen-time');
    assert.match(shown, /generated in \d+ ms, network \(onnxruntime-web\)/);
    const pageBlend = await page.evaluate(() => window.s2m.last().result.report.blend);
    assert.equal(pageBlend, 'pmt');
    await page.waitForTimeout(300);

    console.log(
      JSON.stringify({
        test: 'blend',
        frames: a.frameCount,
        transitions: a.transitions,
        pmt_wasm_ms: Math.round(a.ms),
        pmt_ort_ms: Math.round(b.ms),
        pmt_wasm_network_ms: Math.round(a.networkMs),
        pmt_ort_network_ms: Math.round(b.networkMs),
        first_pmt_wasm_ms: Math.round(a.firstMs),
        first_pmt_ort_ms: Math.round(b.firstMs),
        max_hips_difference_m: Number(maxHips.toExponential(2)),
        mean_hips_to_plan_m: { pmt: Number(a.meanPlanned.toFixed(4)), 'pmt-ort': Number(b.meanPlanned.toFixed(4)) },
        page_shows: shown,
      }),
    );
  },
  { timeoutMs: 300_000 },
);
