// node tests/browser/smoke.mjs
// The web demo in headless Chromium: the module loads, window.s2m answers, the page shows the version
// and the BVH panel works, with no console or page error. Screenshot: build-browser/smoke.png.
import assert from 'node:assert/strict';
import { fixtureText, runBrowserTest } from './harness.mjs';

const minimal = fixtureText('bvh/good/minimal.bvh');
const shortRow = fixtureText('bvh/bad/short_row.bvh');

await runBrowserTest('smoke', async ({ page }) => {
  const version = await page.evaluate(() => window.s2m.version());
  assert.match(version, /^\d+\.\d+\.\d+$/, `version() gave ${JSON.stringify(version)}`);
  assert.equal(await page.textContent('#version'), version, 'the page does not show the version');

  const good = await page.evaluate((t) => window.s2m.bvhInfo(t), minimal);
  assert.deepEqual(
    { ok: good.ok, joints: good.joints, frames: good.frames, fps: good.fps },
    { ok: true, joints: 3, frames: 3, fps: 30 },
    `bvhInfo(minimal.bvh) gave ${JSON.stringify(good)}`,
  );

  const bad = await page.evaluate((t) => window.s2m.bvhInfo(t), shortRow);
  assert.equal(bad.ok, false, `bvhInfo(short_row.bvh) gave ${JSON.stringify(bad)}`);
  assert.ok(
    typeof bad.error === 'string' && bad.error.includes(':20:'),
    `bvhInfo(short_row.bvh).error should name line 20 (":20:"), got ${JSON.stringify(bad.error)}`,
  );

  // The panel, as a user would use it; the good file last, so the screenshot shows it.
  await page.fill('#bvh-input', shortRow);
  await page.waitForSelector('#bvh-info[data-ok="false"]');
  await page.fill('#bvh-input', minimal);
  await page.waitForSelector('#bvh-info[data-ok="true"]');
  assert.equal(await page.textContent('#bvh-info'), '3 joints, 3 frames at 30 fps');
});
