// node wasm/test_pipeline_module.mjs BUILD/wasm/s2m_wasm.mjs REPO
// The pipeline in the embind module under node: the built-in story on the built-in scene with the
// built-in database, as `s2m generate` makes it: the report's segments tile every frame, the frames
// and the Hips are there, the BVH and GLB exports are whole, and bad input is an {ok: false} answer.
import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { pathToFileURL } from 'node:url';
import assert from 'node:assert/strict';

const [modulePath, repo] = process.argv.slice(2);
const { default: createS2M } = await import(pathToFileURL(modulePath).href);
const m = await createS2M({ wasmBinary: readFileSync(join(dirname(modulePath), 's2m_wasm.wasm')) });

assert.equal(m.generate('She walked to the lake.', null, 0, 'inertial').ok, false);   // nothing loaded yet
assert.equal(m.loadLexicon(readFileSync(join(repo, 'data/lexicon.s2mlex'))).ok, true);
const db = m.loadDatabase(readFileSync(join(repo, 'data/default.s2mdb')));
assert.equal(db.ok, true, db.error);
assert.equal(m.loadDatabase(new Uint8Array([1, 2, 3])).ok, false);          // a corrupt database is refused
assert.equal(m.loadDatabase(readFileSync(join(repo, 'data/default.s2mdb'))).ok, true);

const story = JSON.parse(readFileSync(join(repo, 'tests/fixtures/stories/01-default-story.json'), 'utf8')).story;
const t0 = performance.now();
const r = m.generate(story, null, 0, 'inertial');
const ms = performance.now() - t0;
assert.equal(r.ok, true, r.error);
const rep = JSON.parse(r.report);
assert.equal(rep.frame_count, r.frameCount);
assert.equal(rep.actions.length, 8);
const seg = rep.segments;
assert.equal(seg[0].start_frame, 0);
assert.equal(seg.at(-1).end_frame, r.frameCount);
for (let i = 1; i < seg.length; ++i) assert.equal(seg[i - 1].end_frame, seg[i].start_frame);
assert.equal(rep.planned_trajectory.length, r.frameCount);
assert.ok(rep.arrivals.every((a) => a.reached), JSON.stringify(rep.arrivals));

const sk = m.skeleton();
const joints = sk.names.length;
assert.equal(m.frameRotations().length, r.frameCount * joints * 4);
assert.equal(m.frameTranslations().length, r.frameCount * joints * 3);
const hips = m.hipPositions();
assert.equal(hips.length, r.frameCount * 2);
let err = 0;
for (let f = 0; f < r.frameCount; ++f)
  err += Math.hypot(hips[2 * f] - rep.planned_trajectory[f][0], hips[2 * f + 1] - rep.planned_trajectory[f][1]);
assert.ok(err / r.frameCount < 0.3, `Hips follow the planned trajectory: ${err / r.frameCount} m`);

const bvh = m.bvh();
assert.match(bvh, new RegExp(`Frames: ${r.frameCount}\\n`));
const glb = m.glb();
assert.equal(new TextDecoder().decode(glb.slice(0, 4)), 'glTF');
assert.equal(new DataView(glb.buffer).getUint32(8, true), glb.length);

// A ready schedule, slerp transitions, and errors that name their place.
const s = m.generateSchedule('{"actions": [{"text": "walk", "location": "fountain"}, {"text": "bow"}]}', null, 1, 'slerp');
assert.equal(s.ok, true, s.error);
assert.ok(JSON.parse(s.report).segments.some((x) => x.source === 'transition'));
const bad = m.generateSchedule('{"actions": [{"text": "walk", "location": "the moon"}]}', null, 0, 'inertial');
assert.equal(bad.ok, false);
assert.match(bad.error, /^schedule\.json: \/actions\/0\/location: /);
assert.equal(m.generate('', null, 0, 'inertial').ok, false);
assert.match(m.generate(story, null, 0, 'pmt').error, /^blend: /);
assert.equal(m.generate(story, null, 0, 'inertial').ok, true);   // still usable

console.log(`s2m_wasm generate under node: ${r.frameCount} frames (${(r.frameCount / r.fps).toFixed(1)} s) in ${ms.toFixed(0)} ms ` +
            `(pipeline ${r.ms.toFixed(0)} ms), ${joints} joints, GLB ${glb.length} bytes`);
