// node test_llm_fetch.mjs BUILD/wasm/s2m_wasm.mjs REPO_ROOT
// The browser's LLM scheduler (llm_fetch.mjs, fetch() as the transport) against a real HTTP server on
// 127.0.0.1 that answers like a chat-completions endpoint (tests/cli/fake_llm.py, the CLI tests'
// server; the request's model names the scenario): a good answer, JSON inside prose, an invalid
// answer then a good one, a wrong schema, a 500, a timeout, a refused connection; each ends in the
// LLM's schedule or the rule-based fallback with a warning, never a hang, and the key never appears
// in any result. Needs node's fetch(): run without --no-experimental-fetch.
import { spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync, existsSync } from 'node:fs';
import { createServer } from 'node:net';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import assert from 'node:assert/strict';
import { scheduleWithLlm } from './llm_fetch.mjs';

const [modulePath, root] = process.argv.slice(2);
if (!modulePath || !root) {
  console.error('usage: node test_llm_fetch.mjs s2m_wasm.mjs REPO_ROOT');
  process.exit(2);
}
assert.equal(typeof fetch, 'function', 'node has no fetch(): run it without --no-experimental-fetch');

const { default: createS2M } = await import(pathToFileURL(modulePath).href);
const m = await createS2M({ wasmBinary: readFileSync(join(dirname(modulePath), 's2m_wasm.wasm')) });

const work = mkdtempSync(join(tmpdir(), 's2m-llm-fetch-'));
const key = `s2m-test-key-${process.pid}-${Date.now()}`;
const server = spawn('python3', [join(root, 'tests/cli/fake_llm.py'), join(work, 'port'), join(work, 'server.log'), key], {
  stdio: ['ignore', 'inherit', 'inherit'],
});
const sleep = (ms) => new Promise((resolve) => setTimeout(resolve, ms));
let failed = false;
try {
  for (let i = 0; i < 200 && !existsSync(join(work, 'port')); i++) await sleep(25);
  assert.ok(existsSync(join(work, 'port')), 'the fake LLM server did not start');
  const url = `http://127.0.0.1:${readFileSync(join(work, 'port'), 'utf8').trim()}/v1`;
  const log = () => readFileSync(join(work, 'server.log'), 'utf8').split('\n').filter(Boolean);
  const story = 'We ran to the hot dog stand and waved goodbye.';

  /** One run: never throws, never shows the key; its request bodies kept. */
  const run = async (model, more = {}) => {
    const bodies = [];
    const spy = more.fetch ?? ((u, init) => (bodies.push(JSON.parse(init.body)), fetch(u, init)));
    const t0 = Date.now();
    const r = await scheduleWithLlm(m, { story, url, model, apiKey: key, timeoutMs: 10000, ...more, fetch: spy });
    r.ms = Date.now() - t0;
    r.bodies = bodies;
    assert.ok(!JSON.stringify(r).includes(key), `${model}: the key appears in the result`);
    return r;
  };
  // The server's answer: run at the hot dog stand (the food cart's alias), a 4 s wave goodbye.
  const isLlm = (r) =>
    r.ok && r.llm && r.schedule.actions.length === 2 && r.schedule.actions[0].location === 'food cart' &&
    r.schedule.actions[1].duration === 4 && !r.schedule.actions[0].sentence;
  const warned = (r, re) => r.schedule.warnings.some((w) => re.test(w));

  // Before a lexicon: the LLM works, a fallback cannot.
  const early = await run('good');
  assert.ok(isLlm(early), JSON.stringify(early));
  const noLex = await run('error500');
  assert.equal(noLex.ok, false);
  assert.match(noLex.error, /HTTP 500.*loadLexicon/);

  const lex = m.loadLexicon(readFileSync(join(root, 'data/lexicon.s2mlex')));
  assert.ok(lex.ok && lex.words > 100000, JSON.stringify(lex));
  const rules = JSON.parse(m.ruleSchedule(story, null).schedule);
  assert.ok(rules.actions.length >= 2, JSON.stringify(rules));
  const isFallback = (r) => r.ok && !r.llm && JSON.stringify(r.schedule.actions) === JSON.stringify(rules.actions);
  assert.equal(m.ruleSchedule(story, '{"locations": 3}').ok, false);
  assert.match(m.ruleSchedule(story, '{"locations": 3}').error, /^scene\.json: \/locations/);

  // A good answer: the request carries the prompt, the story and the bearer key.
  const good = await run('good');
  assert.ok(isLlm(good), JSON.stringify(good));
  assert.deepEqual(good.schedule.warnings, []);
  assert.equal(good.bodies.length, 1);
  const [system, user] = good.bodies[0].messages;
  assert.equal(good.bodies[0].model, 'good');
  assert.equal(user.content, story);
  assert.ok(system.content.includes('food cart') && system.content.includes('wave goodbye'), system.content);
  assert.ok(log().every((l) => / auth=ok path=\/v1\/chat\/completions$/.test(l)), log().join('\n'));
  // The same with the scene given as JSON text, and with no key.
  const scene = readFileSync(join(root, 'data/default_scene.json'), 'utf8');
  assert.ok(isLlm(await run('good', { sceneJson: scene })));
  assert.ok(isLlm(await run('good', { apiKey: '' })));
  assert.match(log().at(-1), /^good \d+ auth=no /);

  const prose = await run('prose');
  assert.ok(isLlm(prose) && prose.schedule.warnings.length === 0, JSON.stringify(prose));

  // An invalid answer is sent back once with its error (the C++ retry message), then the second is used.
  const retry = await run('invalid-then-good');
  assert.ok(isLlm(retry), JSON.stringify(retry));
  assert.ok(warned(retry, /first answer was invalid/), JSON.stringify(retry.schedule.warnings));
  assert.equal(retry.bodies.length, 2);
  const why = retry.schedule.warnings[0].match(/^the LLM's first answer was invalid \((.+)\); its second was used$/)[1];
  assert.equal(why, 'answer: no JSON object in the answer');   // "{...[{...,]}": its braces never close
  assert.deepEqual(retry.bodies[1].messages.slice(0, 2), retry.bodies[0].messages);
  assert.equal(retry.bodies[1].messages[2].role, 'assistant');
  assert.equal(retry.bodies[1].messages[3].content,
    `That answer is invalid: ${why}. Answer again with only the JSON object, in the same schema.`);

  const wrong = await run('wrong-schema');
  assert.ok(isFallback(wrong), JSON.stringify(wrong));
  assert.ok(warned(wrong, /^LLM scheduler failed \(.*\/actions: missing.*\): the rule-based scheduler made this schedule$/),
    JSON.stringify(wrong.schedule.warnings));
  assert.equal(wrong.bodies.length, 2, 'a bad answer is retried exactly once');

  const e500 = await run('error500');
  assert.ok(isFallback(e500) && warned(e500, /^LLM scheduler failed \(HTTP 500: internal server error\)/), JSON.stringify(e500));
  assert.equal(e500.bodies.length, 1);

  // A timeout: the server answers after 4 s; a 500 ms limit falls back at once, without hanging.
  const slow = await run('timeout', { timeoutMs: 500 });
  assert.ok(isFallback(slow) && warned(slow, /LLM scheduler failed \(request failed: timed out after 0\.5 s/), JSON.stringify(slow));
  assert.ok(slow.ms < 2500, `the 500 ms timeout took ${slow.ms} ms`);
  // A fetch that ignores its AbortSignal and never settles: still the timeout.
  const stuck = await run('good', { timeoutMs: 300, fetch: () => new Promise(() => {}) });
  assert.ok(isFallback(stuck) && warned(stuck, /timed out after 0\.3 s/) && stuck.ms < 2000, JSON.stringify(stuck));

  // A refused connection (a port just closed), a fetch that throws, a URL that is not http(s).
  const free = await new Promise((resolve) => {
    const s = createServer().listen(0, '127.0.0.1', () => {
      const { port } = s.address();
      s.close(() => resolve(port));
    });
  });
  const refused = await run('good', { url: `http://127.0.0.1:${free}/v1` });
  assert.ok(isFallback(refused) && warned(refused, /request failed: fetch failed: ECONNREFUSED/), JSON.stringify(refused));
  const throws = await run('good', { fetch: () => { throw new Error(`boom ${key}`); } });
  assert.ok(isFallback(throws) && warned(throws, /request failed: boom \[API key\]/), JSON.stringify(throws));
  const ftp = await run('good', { url: `ftp://user:${key}@example.com/v1` });
  assert.ok(isFallback(ftp) && warned(ftp, /not an http:\/\/ or https:\/\/ URL/), JSON.stringify(ftp));
  // A server that echoes the key: it never comes back in the result.
  const echo = await run('good', { fetch: async () => new Response(`denied for ${key}`, { status: 401 }) });
  assert.ok(isFallback(echo) && warned(echo, /HTTP 401: denied for \[API key\]/), JSON.stringify(echo));

  // Never throws: a bad scene, a missing story, a missing module.
  const badScene = await run('good', { sceneJson: '{"locations": 3}' });
  assert.equal(badScene.ok, false);
  assert.match(badScene.error, /^scene\.json: \/locations/);
  assert.equal((await scheduleWithLlm(m, { url, model: 'good' })).ok, true);
  assert.equal((await scheduleWithLlm({}, { story, url, model: 'good' })).ok, false);

  assert.ok(!readFileSync(join(work, 'server.log'), 'utf8').includes(key), 'the server log has the key');
  console.log(`llm_fetch under node: ${log().length} requests to the fake LLM, every scenario ok`);
} catch (e) {
  failed = true;
  console.error(e);
} finally {
  server.kill();
  rmSync(work, { recursive: true, force: true });
}
process.exit(failed ? 1 : 0);
