// node tests/browser/scene.mjs
// The page's scene editor: the default scene with the food cart moved (and its obstacle gone), typed
// into the Scene field, then Generate: the character runs to the new place (the planned path ends
// there and so do the rendered Hips), the view draws the edited scene's obstacles; a scene that is
// not valid JSON is an error shown on the page, not a console error, and the page stays usable; the
// blend setting reaches the module (the report's "blend"). Screenshot: build-browser/scene.png.
import assert from 'node:assert/strict';
import { runBrowserTest } from './harness.mjs';

const story = 'We ran to the food cart and waved.';
const where = [4, -6];

await runBrowserTest('scene', async ({ page }) => {
  await page.waitForFunction(() => !document.querySelector('#scrub').disabled, null, { timeout: 60_000 });
  const scene = JSON.parse(await page.inputValue('#scene'));
  scene.locations.find((l) => l.name === 'food cart').position = where;
  scene.obstacles = scene.obstacles.filter((o) => o.name !== 'food cart');

  // Generate sets the status to "busy" when clicked, then to "ready" or "error".
  const generate = async () => {
    await page.click('#generate');
    await page.waitForFunction(() => document.querySelector('#status').dataset.state !== 'busy', null, { timeout: 60_000 });
  };

  await page.click('#scene-panel summary');
  await page.fill('#story', story);
  await page.fill('#scene', JSON.stringify(scene, null, 2));
  await page.selectOption('#blend', 'slerp');
  await generate();
  assert.equal(await page.isHidden('#gen-error'), true, `the page shows an error: ${await page.textContent('#gen-error')}`);

  const r = await page.evaluate(() => {
    const l = window.s2m.last();
    const hips = window.s2m.hipPositions();
    return {
      blend: l.result.report.blend,
      target: l.result.report.actions[0].target,
      end: l.result.report.planned_trajectory.at(-1),
      hipsEnd: hips.at(-1),
      sceneObstacles: JSON.parse(l.scene).obstacles.length,
    };
  });
  assert.equal(r.blend, 'slerp', 'the blend setting did not reach the module');
  assert.deepEqual(r.target, where, "the run's target is not the moved food cart");
  assert.ok(Math.hypot(r.end[0] - where[0], r.end[1] - where[1]) < 1.5, `the path ends at ${r.end}`);
  assert.ok(Math.hypot(r.hipsEnd[0] - where[0], r.hipsEnd[1] - where[1]) < 1.5, `the Hips end at ${r.hipsEnd}`);
  assert.equal(r.sceneObstacles, scene.obstacles.length, 'the view does not show the edited scene');

  // A broken scene: an error on the page, then the default scene works again.
  await page.fill('#scene', '{"locations": ');
  await generate();
  assert.equal(await page.isHidden('#gen-error'), false, 'a broken scene shows no error');
  assert.match(await page.textContent('#gen-error'), /scene/);
  assert.equal(await page.getAttribute('#status', 'data-state'), 'error');
  await page.click('#scene-reset');
  await page.selectOption('#blend', 'inertial');
  await generate();
  assert.equal(await page.isHidden('#gen-error'), true);
  assert.equal(await page.evaluate(() => window.s2m.last().result.report.blend), 'inertial');
  await page.waitForTimeout(500);
});
