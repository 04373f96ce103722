// Helpers for the headless-browser tests (tests/browser/*.mjs):
//
//   serveStatic(root)      a tiny static file server on 127.0.0.1 (a free port), correct MIME types
//   launchBrowser()        Debian's /usr/bin/chromium through playwright-core, fresh profile
//   openDemo(context, url) a page that records console errors, page errors, failed and external
//                          requests; resolves once window.s2m.ready has
//   runBrowserTest(name, fn)  all of the above around fn({page, url, errors, s2m}); saves a
//                          screenshot to build-browser/NAME.png, fails (exit 1) on any thrown error
//                          or recorded page error, with a clear message
//   fixtureText(rel)       the text of tests/fixtures/REL
//
// S2M_DEMO_URL=http://127.0.0.1:5173/ runs the tests against a running server instead (npm run dev).
//
// The page is served from web_demo/dist/ (npm --prefix web_demo run build). Every request that does
// not go to the local server is aborted and counted as an error: the demo must work offline.
import { createServer } from 'node:http';
import { createReadStream, readFileSync, statSync } from 'node:fs';
import { mkdir, mkdtemp, rm } from 'node:fs/promises';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, extname, join, normalize, resolve, sep } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');
export const DIST = join(ROOT, 'web_demo', 'dist');
export const ARTEFACTS = join(ROOT, 'build-browser');
export const CHROMIUM = process.env.S2M_CHROMIUM ?? '/usr/bin/chromium';

// Chromium's flags for this machine (docs: /work/shared/toolchain.md).
export const CHROMIUM_ARGS = [
  '--no-sandbox',
  '--disable-gpu',
  '--disable-quic',
  '--no-first-run',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

export const MIME_TYPES = {
  '.html': 'text/html; charset=utf-8',
  '.js': 'text/javascript; charset=utf-8',
  '.mjs': 'text/javascript; charset=utf-8',
  '.css': 'text/css; charset=utf-8',
  '.json': 'application/json; charset=utf-8',
  '.map': 'application/json; charset=utf-8',
  '.wasm': 'application/wasm',
  '.txt': 'text/plain; charset=utf-8',
  '.bvh': 'text/plain; charset=utf-8',
  '.svg': 'image/svg+xml',
  '.png': 'image/png',
  '.jpg': 'image/jpeg',
  '.ico': 'image/x-icon',
  '.glb': 'model/gltf-binary',
  '.gltf': 'model/gltf+json',
  '.bin': 'application/octet-stream',
  '.onnx': 'application/octet-stream',
};

/** The text of a committed fixture, tests/fixtures/REL. */
export function fixtureText(rel) {
  return readFileSync(join(ROOT, 'tests', 'fixtures', rel), 'utf8');
}

/**
 * Serves the folder `root` on 127.0.0.1 at a free port. Options: `headers` added to every response
 * (e.g. COOP/COEP for threaded wasm). Resolves to {url, port, close()}.
 */
export async function serveStatic(root = DIST, { headers = {} } = {}) {
  const base = resolve(root);
  const server = createServer((req, res) => {
    const send = (status, text) => {
      res.writeHead(status, { 'Content-Type': 'text/plain; charset=utf-8', ...headers });
      res.end(text);
    };
    if (req.method !== 'GET' && req.method !== 'HEAD') return send(405, 'method not allowed');
    let path;
    try {
      path = decodeURIComponent(new URL(req.url, 'http://localhost').pathname);
    } catch {
      return send(400, 'bad request');
    }
    let file = normalize(join(base, path));
    if (file !== base && !file.startsWith(base + sep)) return send(403, 'forbidden');
    let st;
    try {
      st = statSync(file);
      if (st.isDirectory()) {
        file = join(file, 'index.html');
        st = statSync(file);
      }
    } catch {
      return send(404, 'not found');
    }
    res.writeHead(200, {
      'Content-Type': MIME_TYPES[extname(file).toLowerCase()] ?? 'application/octet-stream',
      'Content-Length': st.size,
      'Cache-Control': 'no-store',
      ...headers,
    });
    if (req.method === 'HEAD') return res.end();
    createReadStream(file).pipe(res);
  });
  await new Promise((ok, fail) => {
    server.once('error', fail);
    server.listen(0, '127.0.0.1', ok);
  });
  const { port } = server.address();
  return {
    url: `http://127.0.0.1:${port}/`,
    port,
    close: () =>
      new Promise((ok) => {
        server.closeAllConnections?.();
        server.close(() => ok());
      }),
  };
}

/** playwright-core, from web_demo's node_modules (npm --prefix web_demo ci). */
export async function playwright() {
  const require = createRequire(join(ROOT, 'web_demo', 'package.json'));
  let entry;
  try {
    entry = require.resolve('playwright-core');
  } catch {
    throw new Error('playwright-core is not installed: run `npm --prefix web_demo ci` (scripts/setup.sh does)');
  }
  const mod = await import(pathToFileURL(entry).href);
  return mod.default ?? mod;
}

/**
 * Launches headless Chromium with a fresh profile. Resolves to {context, close()}; close() also
 * removes the profile folder.
 */
export async function launchBrowser({ viewport = { width: 1280, height: 800 } } = {}) {
  const { chromium } = await playwright();
  const userDataDir = await mkdtemp(join(tmpdir(), 's2m-chromium-'));
  let context;
  try {
    context = await chromium.launchPersistentContext(userDataDir, {
      executablePath: CHROMIUM,
      headless: true,
      args: CHROMIUM_ARGS,
      viewport,
      timeout: 60_000,
    });
  } catch (e) {
    await rm(userDataDir, { recursive: true, force: true });
    throw new Error(`could not launch ${CHROMIUM}: ${e.message}`);
  }
  return {
    context,
    close: async () => {
      await context.close().catch(() => {});
      await rm(userDataDir, { recursive: true, force: true });
    },
  };
}

/**
 * Opens `url` in a new page of `context`, recording every problem in `errors` (strings): console
 * errors, uncaught page errors, crashes, failed requests, HTTP errors, requests leaving `url`'s
 * origin (aborted). Awaits window.s2m.ready (its rejection is thrown). Resolves to {page, errors}.
 */
export async function openDemo(context, url, { readyTimeout = 60_000 } = {}) {
  const origin = new URL(url).origin;
  const errors = [];
  await context.route('**/*', (route) => {
    const u = route.request().url();
    if (u.startsWith(origin + '/') || u.startsWith('data:') || u.startsWith('blob:')) return route.continue();
    errors.push(`request outside the local server (the demo must work offline): ${u}`);
    return route.abort();
  });
  const page = await context.newPage();
  page.on('console', (msg) => {
    if (msg.type() === 'error') {
      const loc = msg.location();
      errors.push(`console error: ${msg.text()}${loc?.url ? ` (${loc.url}:${loc.lineNumber})` : ''}`);
    }
  });
  page.on('pageerror', (e) => errors.push(`page error: ${e.stack ?? e.message ?? e}`));
  page.on('crash', () => errors.push('page crashed'));
  page.on('requestfailed', (r) => errors.push(`request failed: ${r.url()} (${r.failure()?.errorText})`));
  page.on('response', (r) => {
    if (r.status() >= 400) errors.push(`HTTP ${r.status()}: ${r.url()}`);
  });

  await page.goto(url, { waitUntil: 'load', timeout: 60_000 });
  await page.waitForFunction(() => typeof window.s2m === 'object' && window.s2m !== null, null, {
    timeout: readyTimeout,
  });
  const ready = await page.evaluate(
    (ms) =>
      Promise.race([
        window.s2m.ready.then(() => ({ ok: true })),
        new Promise((ok) => setTimeout(() => ok({ ok: false, error: `not ready after ${ms} ms` }), ms)),
      ]).catch((e) => ({ ok: false, error: String(e?.stack ?? e) })),
    readyTimeout,
  );
  if (!ready.ok) throw new Error(`window.s2m.ready failed: ${ready.error}`);
  return { page, errors };
}

/**
 * Runs one browser test: serves web_demo/dist, launches Chromium, opens the demo, calls
 * `await fn({page, url, errors})`, saves build-browser/NAME.png, then fails when fn threw or any
 * error was recorded. Sets process.exitCode (1 on failure) and prints a one-line verdict.
 */
export async function runBrowserTest(name, fn, { timeoutMs = 180_000, serve = {} } = {}) {
  const t0 = Date.now();
  const problems = [];
  let server, browser, page, errors = [];
  const timer = setTimeout(() => {
    console.error(`${name}: FAILED: timed out after ${timeoutMs} ms`);
    process.exit(1);
  }, timeoutMs);
  try {
    let url = process.env.S2M_DEMO_URL;
    if (!url) {
      try {
        statSync(join(DIST, 'index.html'));
      } catch {
        throw new Error(`${join(DIST, 'index.html')} is missing: run \`npm --prefix web_demo run build\``);
      }
      server = await serveStatic(DIST, serve);
      url = server.url;
    }
    browser = await launchBrowser();
    ({ page, errors } = await openDemo(browser.context, url));
    await fn({ page, url, errors });
  } catch (e) {
    problems.push(e?.stack ?? String(e));
  } finally {
    if (page) {
      try {
        await mkdir(ARTEFACTS, { recursive: true });
        await page.screenshot({ path: join(ARTEFACTS, `${name}.png`), fullPage: true });
      } catch (e) {
        problems.push(`screenshot failed: ${e.message}`);
      }
    }
    await browser?.close();
    await server?.close();
    clearTimeout(timer);
  }
  problems.push(...errors);
  const secs = ((Date.now() - t0) / 1000).toFixed(1);
  if (problems.length > 0) {
    console.error(`${name}: FAILED (${secs} s)`);
    for (const p of problems) console.error(`  - ${p.replace(/\n/g, '\n    ')}`);
    process.exitCode = 1;
    return false;
  }
  console.log(`${name}: passed (${secs} s; screenshot build-browser/${name}.png)`);
  return true;
}
