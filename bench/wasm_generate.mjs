// node --no-experimental-fetch bench/wasm_generate.mjs [build-wasm/wasm/s2m_wasm.mjs] [RUNS]
// The built-in story through the WebAssembly pipeline under node: the first call (it builds the text
// matcher) and the median of the repeat calls, with the report's stage timings. Compare with the
// native report's schedule + path + retrieval (`s2m generate`, timing_ms; its "write" is file output,
// which the module does not do).
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';

const modulePath = process.argv[2] || 'build-wasm/wasm/s2m_wasm.mjs';
const runs = Number(process.argv[3] || 9);
const { default: createS2M } = await import(pathToFileURL(modulePath).href);
const m = await createS2M({ wasmBinary: readFileSync(join(dirname(modulePath), 's2m_wasm.wasm')) });
m.loadLexicon(readFileSync('data/lexicon.s2mlex'));
m.loadDatabase(readFileSync('data/default.s2mdb'));
const story = JSON.parse(readFileSync('tests/fixtures/stories/01-default-story.json', 'utf8')).story;
const times = [];
let first = null;
for (let i = 0; i <= runs; ++i) {
  const r = m.generate(story, null, 0, 'inertial');
  if (!r.ok) throw new Error(r.error);
  const t = JSON.parse(r.report).timing_ms;
  if (i === 0) first = t; else times.push(t);
}
const median = (k) => { const v = times.map((t) => t[k]).sort((a, b) => a - b); return v[v.length >> 1]; };
console.log(JSON.stringify({ first_total_ms: first.total, repeat_median_ms: { schedule: median('schedule'), path: median('path'),
  retrieval: median('retrieval'), total: median('total') }, runs }));
