// node tests/cli/validate_gltf.mjs FILE.glb...: runs the Khronos glTF validator (npm gltf-validator,
// installed in web_demo/node_modules by scripts/setup.sh) on each file, prints a summary line and the
// errors and warnings, and exits 1 if any file has an error (or cannot be validated).
import fs from 'node:fs';
import path from 'node:path';
import { createRequire } from 'node:module';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const webDemo = path.resolve(here, '../../web_demo');
let validator;
try {
  validator = createRequire(path.join(webDemo, 'package.json'))('gltf-validator');
} catch (e) {
  console.error(`validate_gltf: gltf-validator is not installed in ${webDemo}/node_modules ` +
                `(scripts/setup.sh installs it): ${e.message}`);
  process.exit(1);
}

const files = process.argv.slice(2);
if (files.length === 0) {
  console.error('usage: node validate_gltf.mjs FILE.glb...');
  process.exit(2);
}
const severities = ['error', 'warning', 'info', 'hint'];
let failed = false;
for (const file of files) {
  let report;
  try {
    report = await validator.validateBytes(new Uint8Array(fs.readFileSync(file)), {
      uri: path.basename(file), maxIssues: 0,
    });
  } catch (e) {
    console.error(`${file}: cannot validate: ${e}`);
    failed = true;
    continue;
  }
  const i = report.issues;
  const infos = [...new Set(i.messages.filter((m) => m.severity >= 2).map((m) => m.code))];
  console.log(`${file}: ${i.numErrors} errors, ${i.numWarnings} warnings, ${i.numInfos} infos` +
              (infos.length ? ` (${infos.join(', ')})` : '') + `, ${i.numHints} hints` +
              ` (glTF validator ${report.validatorVersion})`);
  for (const m of i.messages)
    if (m.severity <= 1) console.log(`  ${severities[m.severity]} ${m.code} at ${m.pointer ?? m.offset ?? '?'}: ${m.message}`);
  if (i.numErrors > 0) failed = true;
}
process.exit(failed ? 1 : 0);
