// The real browsers the tests use: Debian's headless Chromium, driven by playwright-core with
// `executablePath` set to the `chromium` found on PATH (no browser download), and Debian's
// Firefox ESR, headless, on a page served from 127.0.0.1 that POSTs its answer back (no driver).
// Both install with `apt-get install chromium firefox-esr`.
//
// `findBrowser(name)` says where a browser is or why it is not there (the tests print that reason
// when they skip). `Server` serves the pages: the dweet page (site.js around one dweet) and
// whatever a caller registers.

import { execFileSync, spawn } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createServer } from 'node:http';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
/** The repository root. */
export const ROOT = join(here, '..', '..', '..');
/** src/js/prelude.js: the seeded Math.random both engines install. */
export const PRELUDE_JS = readFileSync(join(ROOT, 'src', 'js', 'prelude.js'), 'utf8');
const SITE_JS = readFileSync(join(here, 'site.js'), 'utf8');

/** The executables each browser may go by on PATH. */
const NAMES = { chromium: ['chromium', 'chromium-browser'], firefox: ['firefox-esr', 'firefox'] };

/** `{ path }` of the browser on PATH, or `{ reason }` why it cannot be used. */
export function findBrowser(name) {
  for (const exe of NAMES[name] ?? []) {
    try {
      const p = execFileSync('sh', ['-c', `command -v ${exe}`], { encoding: 'utf8' }).trim();
      if (p) return { path: p };
    } catch {
      // not this name
    }
  }
  return { reason: `no ${(NAMES[name] ?? [name]).join(' or ')} on PATH (apt-get install -y ${name === 'firefox' ? 'firefox-esr' : 'chromium'})` };
}

/** playwright-core from this folder's node_modules, or null with the reason in `.reason`. */
export function playwright() {
  const req = createRequire(join(here, 'package.json'));
  try {
    return req('playwright-core');
  } catch (e) {
    const err = new Error(`playwright-core is not installed: (cd tests/harness/browser && npm install --no-package-lock) (${e.message.split('\n')[0]})`);
    err.skip = true;
    throw err;
  }
}

/** Starts headless Chromium; resolves to the playwright Browser. */
export async function launchChromium() {
  const f = findBrowser('chromium');
  if (!f.path) {
    const e = new Error(f.reason);
    e.skip = true;
    throw e;
  }
  const { chromium } = playwright();
  // Software raster (no GPU here): Skia's CPU rasterizer, the same on every run.
  return chromium.launch({ executablePath: f.path, args: ['--no-sandbox', '--disable-gpu', '--disable-gpu-compositing'] });
}

/** The dweet page's HTML for `code` with Math.random seeded by `seed`. */
export function dweetPage(code, seed) {
  const data = JSON.stringify({ code, seed, prelude: PRELUDE_JS }).replace(/</g, '\\u003c');
  return (
    '<!doctype html><html><head><meta charset="utf-8"><style>body{margin:0;background:white}' +
    'canvas{width:100%;background:white}</style></head><body><canvas id="c"></canvas>' +
    `<script>window.__DWEET = ${data};</script><script>${SITE_JS.replace(/<\/script/gi, '<\\/script')}</script></body></html>`
  );
}

/**
 * A server on 127.0.0.1: `route(path, handler)` registers `handler(req, body: Buffer) ->
 * {type, body} | Promise`. `url(path)` gives the full address.
 */
export class Server {
  constructor() {
    this.routes = new Map();
    this.srv = createServer((q, s) => {
      const chunks = [];
      q.on('data', (d) => chunks.push(d));
      q.on('end', async () => {
        const path = q.url.split('?')[0];
        const h = this.routes.get(path) ?? [...this.routes.entries()].find(([k]) => k.endsWith('*') && path.startsWith(k.slice(0, -1)))?.[1];
        if (!h) {
          s.statusCode = 404;
          s.end();
          return;
        }
        try {
          const r = await h(q, Buffer.concat(chunks));
          s.setHeader('content-type', r?.type ?? 'text/plain');
          s.setHeader('cache-control', 'no-store');
          s.end(r?.body ?? 'ok');
        } catch (e) {
          s.statusCode = 500;
          s.end(String(e));
        }
      });
    });
  }
  /** Listens on a free port of 127.0.0.1. */
  start() {
    return new Promise((resolve) => this.srv.listen(0, '127.0.0.1', () => resolve(this)));
  }
  route(path, handler) {
    this.routes.set(path, handler);
  }
  url(path) {
    return `http://127.0.0.1:${this.srv.address().port}${path}`;
  }
  close() {
    this.srv.close();
  }
}

/**
 * Runs `pageHtml` in headless Firefox: the page must POST its answer (JSON) to `/answer`;
 * `routes` ({path: handler}) are served beside it. Resolves to `{ answer, userAgent }`; rejects
 * after `timeoutMs`.
 */
export async function inFirefox(pageHtml, { routes = {}, timeoutMs = 120_000 } = {}) {
  const f = findBrowser('firefox');
  if (!f.path) {
    const e = new Error(f.reason);
    e.skip = true;
    throw e;
  }
  const srv = await new Server().start();
  const prof = mkdtempSync(join(tmpdir(), 'dweet-ff-'));
  let ff = null;
  try {
    return await new Promise((resolve, reject) => {
      srv.route('/', () => ({ type: 'text/html; charset=utf-8', body: pageHtml }));
      for (const [k, h] of Object.entries(routes)) srv.route(k, h);
      srv.route('/answer', (q, body) => {
        resolve({ answer: JSON.parse(body.toString('utf8')), userAgent: q.headers['user-agent'] });
        return { body: 'ok' };
      });
      ff = spawn(f.path, ['--headless', '--no-remote', '--profile', prof, srv.url('/')], { stdio: 'ignore' });
      ff.on('error', reject);
      setTimeout(() => reject(new Error(`firefox gave no answer in ${timeoutMs / 1000} s`)), timeoutMs).unref();
    });
  } finally {
    if (ff) ff.kill();
    srv.close();
    rmSync(prof, { recursive: true, force: true });
  }
}
