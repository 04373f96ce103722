// node wasm/test_module.mjs BUILD/wasm/s2m_wasm.mjs tests/fixtures
// Loads the embind module under node (no browser) and checks version() and bvhInfo().
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import assert from 'node:assert/strict';

const [modulePath, fixtures] = process.argv.slice(2);
if (!modulePath || !fixtures) {
  console.error('usage: node test_module.mjs s2m_wasm.mjs FIXTURES_DIR');
  process.exit(2);
}

const { default: createS2M } = await import(pathToFileURL(modulePath).href);
// Hand the binary over: no fetch() or file-URL loading inside the factory.
const wasmBinary = readFileSync(join(dirname(modulePath), 's2m_wasm.wasm'));
const m = await createS2M({ wasmBinary });

assert.match(m.version(), /^\d+\.\d+\.\d+$/);

const good = m.bvhInfo(readFileSync(join(fixtures, 'bvh/good/minimal.bvh'), 'utf8'));
assert.deepEqual(good, { ok: true, joints: 3, frames: 3, fps: 30, error: '' });

const bad = m.bvhInfo(readFileSync(join(fixtures, 'bvh/bad/short_row.bvh'), 'utf8'));
assert.equal(bad.ok, false);
assert.match(bad.error, /^input\.bvh:20: /);

// A failure must leave the module usable (exceptions are caught, not aborts).
assert.equal(m.bvhInfo('').ok, false);
assert.equal(m.bvhInfo(readFileSync(join(fixtures, 'bvh/good/minimal.bvh'), 'utf8')).ok, true);

console.log(`s2m_wasm ${m.version()} under node: ok (${bad.error})`);
