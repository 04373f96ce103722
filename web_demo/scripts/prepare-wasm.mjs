// Puts the embind module (s2m_wasm.mjs + s2m_wasm.wasm) into src/generated/ (git-ignored) for Vite.
//
// It is copied from the WebAssembly build, build-wasm/wasm/ (or $S2M_WASM_BUILD_DIR/wasm/). When the
// module is not there, or S2M_WASM_REBUILD=1, it is built first with
// `scripts/stages/50-wasm.sh --module-only` (configure + build of that one target, no tests).
// The data the page loads (data/lexicon.s2mlex, data/default.s2mdb, data/default_scene.json, the
// transition network data/pmt.safetensors and its ONNX export data/pmt.onnx) and the
// LLM scheduler's fetch() driver (wasm/llm_fetch.mjs) are copied there too, so that Vite emits them
// as static assets (never committed copies).
// Run by `npm run build` and `npm run dev` (their pre-scripts).
import { spawnSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync } from 'node:fs';
import { basename, dirname, join, relative, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';

const demo = resolve(dirname(fileURLToPath(import.meta.url)), '..');
const root = resolve(demo, '..');
const buildDir = resolve(root, process.env.S2M_WASM_BUILD_DIR ?? 'build-wasm');
const from = join(buildDir, 'wasm');
const to = join(demo, 'src', 'generated');
const files = ['s2m_wasm.mjs', 's2m_wasm.wasm'];

const missing = () => files.filter((f) => !existsSync(join(from, f)));

if (missing().length > 0 || process.env.S2M_WASM_REBUILD === '1') {
  console.log(`prepare-wasm: building the module into ${relative(root, from)}/`);
  const r = spawnSync('bash', [join(root, 'scripts/stages/50-wasm.sh'), '--module-only'], {
    cwd: root,
    stdio: 'inherit',
    env: { ...process.env, S2M_WASM_BUILD_DIR: buildDir },
  });
  if (r.status !== 0) {
    console.error('prepare-wasm: the WebAssembly build failed (scripts/stages/50-wasm.sh --module-only)');
    process.exit(1);
  }
  if (missing().length > 0) {
    console.error(`prepare-wasm: ${missing().join(', ')} still missing in ${from}`);
    process.exit(1);
  }
}

mkdirSync(to, { recursive: true });
for (const f of files) copyFileSync(join(from, f), join(to, f));
console.log(`prepare-wasm: ${files.join(' + ')} -> ${relative(root, to)}/`);

const extras = [
  'data/lexicon.s2mlex',
  'data/default.s2mdb',
  'data/default_scene.json',
  'data/pmt.safetensors',
  'data/pmt.onnx',
  'wasm/llm_fetch.mjs',
];
for (const rel of extras) {
  const src = join(root, rel);
  if (!existsSync(src)) {
    console.error(`prepare-wasm: ${rel} is missing`);
    process.exit(1);
  }
  copyFileSync(src, join(to, basename(rel)));
}
console.log(`prepare-wasm: ${extras.join(' + ')} -> ${relative(root, to)}/`);
