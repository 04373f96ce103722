// node tests/browser/generate.mjs
// The default story in the web demo, in headless Chromium: window.s2m.generate(story, null) makes
// more than 2000 frames whose report's segments tile the frames; the Hips of the skeleton the page
// renders (window.s2m.hipPositions()) follow report.planned_trajectory (mean distance < 0.3 m, and
// they agree with the module's own Hips); the page's "Download GLB" gives a file that three.js's
// GLTFLoader (in the page) loads back with one key
// per frame and the Khronos glTF validator accepts; the page shows the timeline and the
// generation time; no console or page error. Screenshot: build-browser/generate.png.
// Prints one JSON line: {"test": "generate", "frames": ..., "ms": ..., ...}: ms is the module's
// generation time in the browser (a second generation: the first builds the text matcher), wall_ms
// the whole window.s2m.generate() call, *_at_ms since the navigation began (ready, the first motion
// the page showed by itself), first_motion_after_load_ms since the load event.
import assert from 'node:assert/strict';
import { readFile } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { join } from 'node:path';
import { ROOT, fixtureText, runBrowserTest } from './harness.mjs';

const validator = createRequire(join(ROOT, 'web_demo', 'package.json'))('gltf-validator');

const story = JSON.parse(fixtureText('stories/01-default-story.json')).story;

await runBrowserTest('generate', async ({ page }) => {
  // The page generates the default story by itself once ready: the character moves.
  await page.waitForFunction(() => document.querySelector('#scrub') && !document.querySelector('#scrub').disabled, null, {
    timeout: 60_000,
  });

  const timing = await page.evaluate(() => ({
    ...window.s2m.timing,
    loadEventEnd: performance.getEntriesByType('navigation')[0].loadEventEnd,
    firstGenerateMs: window.s2m.last()?.result.ms,
  }));
  assert.ok(timing.firstMotionAt > 0, 'the page did not show a motion by itself');

  const r = await page.evaluate(async (text) => {
    const t0 = performance.now();
    const res = await window.s2m.generate(text, null);
    const wall = performance.now() - t0;
    const hips = window.s2m.hipPositions();
    const mod = window.s2m.module().hipPositions();
    let plannedErr = 0, moduleErr = 0;
    const traj = res.report.planned_trajectory;
    for (let f = 0; f < hips.length; f++) {
      plannedErr += Math.hypot(hips[f][0] - traj[f][0], hips[f][1] - traj[f][1]);
      moduleErr = Math.max(moduleErr, Math.hypot(hips[f][0] - mod[2 * f], hips[f][1] - mod[2 * f + 1]));
    }
    return {
      frameCount: res.frameCount,
      fps: res.fps,
      ms: res.ms,
      wall,
      segments: res.report.segments.map((s) => [s.start_frame, s.end_frame]),
      actions: res.report.actions.length,
      trajectory: traj.length,
      reportFrames: res.report.frame_count,
      hips: hips.length,
      meanPlanned: plannedErr / Math.max(1, hips.length),
      maxModule: moduleErr,
    };
  }, story);

  assert.ok(r.frameCount > 2000, `frameCount ${r.frameCount} should be > 2000`);
  assert.equal(r.reportFrames, r.frameCount, 'report.frame_count');
  assert.equal(r.trajectory, r.frameCount, 'planned_trajectory has one point per frame');
  assert.equal(r.hips, r.frameCount, 'hipPositions() has one point per frame');
  const seg = r.segments;
  assert.ok(seg.length > 0, 'no segments');
  assert.equal(seg[0][0], 0, 'the first segment starts at frame 0');
  assert.equal(seg.at(-1)[1], r.frameCount, 'the last segment ends at frameCount');
  for (let i = 1; i < seg.length; i++) assert.equal(seg[i][0], seg[i - 1][1], `segment ${i} does not start where ${i - 1} ends`);
  assert.ok(r.meanPlanned < 0.3, `the rendered Hips are ${r.meanPlanned.toFixed(3)} m from the planned trajectory (mean)`);
  assert.ok(r.maxModule < 1e-3, `the rendered Hips differ from the module's by up to ${r.maxModule} m`);

  // The page shows what it made.
  const blocks = await page.locator('#timeline .action').count();
  assert.equal(blocks, r.actions, 'one timeline block per action');
  assert.match(await page.textContent('#gen-time'), /generated in \d+ ms/);

  // The GLB download, loaded back by three.js's GLTFLoader in the page.
  const [download] = await Promise.all([page.waitForEvent('download'), page.click('#download-glb')]);
  assert.equal(download.suggestedFilename(), 'story2motion.glb');
  const glb = await readFile(await download.path());
  assert.equal(glb.subarray(0, 4).toString('latin1'), 'glTF', 'the download is not a GLB');
  const loaded = await page.evaluate(async (b64) => {
    const bin = atob(b64);
    const bytes = new Uint8Array(bin.length);
    for (let i = 0; i < bin.length; i++) bytes[i] = bin.charCodeAt(i);
    return window.s2m.loadGlb(bytes);
  }, glb.toString('base64'));
  assert.ok(loaded.animations.length >= 1, 'the GLB has no animation');
  assert.equal(loaded.animations[0].times, r.frameCount, "the animation's time accessor count is not frameCount");
  // And the Khronos glTF validator finds no error in it.
  const v = await validator.validateBytes(new Uint8Array(glb));
  assert.equal(v.issues.numErrors, 0, `gltf-validator: ${JSON.stringify(v.issues.messages.slice(0, 5))}`);

  // The BVH download names the frame count.
  const [bvhDownload] = await Promise.all([page.waitForEvent('download'), page.click('#download-bvh')]);
  const bvh = await readFile(await bvhDownload.path(), 'utf8');
  assert.match(bvh, new RegExp(`Frames: ${r.frameCount}\\n`));

  // Let it play a little for the screenshot.
  await page.waitForTimeout(500);

  console.log(
    JSON.stringify({
      test: 'generate',
      frames: r.frameCount,
      fps: r.fps,
      ms: Math.round(r.ms),
      first_generate_ms: Math.round(timing.firstGenerateMs),
      wall_ms: Math.round(r.wall),
      mean_hips_to_plan_m: Number(r.meanPlanned.toFixed(4)),
      glb_bytes: glb.length,
      fetched_at_ms: Math.round(timing.fetchedAt),
      load_lexicon_ms: Math.round(timing.lexiconMs),
      load_database_ms: Math.round(timing.databaseMs),
      ready_at_ms: Math.round(timing.readyAt),
      first_motion_at_ms: Math.round(timing.firstMotionAt),
      first_motion_after_load_ms: Math.round(timing.firstMotionAt - timing.loadEventEnd),
    }),
  );
});
