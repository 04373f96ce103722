// node tests/browser/llm.mjs
// The page's LLM scheduler setting: with an endpoint in the LLM field, Generate asks it for the schedule
// (a POST of a chat-completions request, answered here by a route on the page's own origin with the
// CLI tests' canned good answer, tests/cli/fake_llm.py's GOOD) and animates that schedule
// (Module.generateSchedule); the timeline shows its two actions. Then, the field emptied, the
// rule-based scheduler is back. No console or page error. Screenshot: build-browser/llm.png.
import assert from 'node:assert/strict';
import { runBrowserTest } from './harness.mjs';

const GOOD = { actions: [{ text: 'run', location: 'hot dog stand' }, { text: 'wave goodbye', duration: 4 }] };
const story = 'We ran to the hot dog stand and waved goodbye.';

await runBrowserTest('llm', async ({ page, url }) => {
  await page.waitForFunction(() => !document.querySelector('#scrub').disabled, null, { timeout: 60_000 });

  const requests = [];
  await page.route(`${url}fake-llm/v1/chat/completions`, async (route) => {
    const req = route.request();
    requests.push({ method: req.method(), auth: req.headers()['authorization'], body: JSON.parse(req.postData()) });
    await route.fulfill({
      status: 200,
      contentType: 'application/json',
      body: JSON.stringify({
        id: 'fake',
        object: 'chat.completion',
        choices: [{ index: 0, message: { role: 'assistant', content: JSON.stringify(GOOD) } }],
      }),
    });
  });

  const before = await page.textContent('#gen-time');
  await page.fill('#story', story);
  await page.click('#llm summary');
  await page.fill('#llm-url', `${url}fake-llm/v1`);
  await page.fill('#llm-model', 'test-model');
  await page.fill('#llm-key', 'secret-key');
  await page.click('#generate');
  await page.waitForFunction((b) => document.querySelector('#gen-time').textContent !== b, before, { timeout: 60_000 });

  assert.equal(requests.length, 1, `expected one request to the LLM, got ${requests.length}`);
  assert.equal(requests[0].method, 'POST');
  assert.equal(requests[0].auth, 'Bearer secret-key');
  assert.equal(requests[0].body.model, 'test-model');
  assert.ok(requests[0].body.messages.some((m) => m.content === story), 'the request does not carry the story');

  const last = await page.evaluate(() => {
    const l = window.s2m.last();
    return { schedule: l.result.schedule, actions: l.result.report.actions.map((a) => [a.text, a.location ?? null]) };
  });
  assert.equal(last.schedule?.llm, true, `the schedule is not the LLM's: ${JSON.stringify(last.schedule)}`);
  assert.deepEqual(last.actions, [['run', 'food cart'], ['wave goodbye', null]]);
  assert.equal(await page.locator('#timeline .action').count(), 2);
  assert.equal(await page.textContent('#gen-error'), '', 'the page shows an error');

  // The field emptied: the rule-based scheduler, no request.
  await page.fill('#llm-url', '');
  const r = await page.evaluate((s) => window.s2m.generate(s, null), story);
  assert.equal(r.schedule, undefined);
  assert.equal(requests.length, 1);
  await page.fill('#llm-url', `${url}fake-llm/v1`);   // for the screenshot
  await page.click('#generate');
  await page.waitForTimeout(800);
});
