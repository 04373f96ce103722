#!/usr/bin/env bash
# The web demo in headless Chromium: builds the embind module (if 50-wasm has not), the static site
# web_demo/dist/ (npm run build), then runs every browser test tests/browser/*.mjs except the
# harness. Screenshots land in build-browser/ (CI artefacts).
set -euo pipefail
cd "$(dirname "$0")/../.."
export JOBS=${JOBS:-$(nproc)}

[ -x /usr/bin/chromium ] || { echo "60-browser: /usr/bin/chromium not found (scripts/setup.sh installs it)" >&2; exit 1; }
if [ ! -d web_demo/node_modules/playwright-core ] || [ ! -d web_demo/node_modules/vite ]; then
  npm --prefix web_demo ci --no-audit --no-fund --loglevel=error
fi

# The module: a no-op when 50-wasm has just built it.
bash scripts/stages/50-wasm.sh --module-only
npm --prefix web_demo run build --silent
[ -f web_demo/dist/index.html ] || { echo "60-browser: web_demo/dist/index.html was not built" >&2; exit 1; }

mkdir -p build-browser
status=0
for test in tests/browser/*.mjs; do
  [ "$(basename "$test")" = harness.mjs ] && continue
  node "$test" || status=1
done
# The in-browser benchmark once, briefly (it must keep working; its numbers under CI's load are not
# the README's): build-browser/bench.json.
node bench/browser_bench.mjs --runs 1 --network-runs 1 >build-browser/bench.json || status=1
exit $status
