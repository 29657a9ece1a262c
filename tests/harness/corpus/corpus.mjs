// Finding and reading the dweet corpus (971 real dweets from the site, kept in the project's
// shared folder, never copied into the repository), and picking a deterministic sample of it.

import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { ROOT } from './runner.mjs';

/**
 * Where the corpus is: `explicit` (--corpus), else $DWEET_CORPUS, else `shared/` beside the
 * repository (as CI lays it out), else /work/shared. Throws naming every place tried.
 */
export function corpusPath(explicit) {
  const tried = [explicit, process.env.DWEET_CORPUS, join(ROOT, '..', 'shared', 'dweets-corpus.json'), '/work/shared/dweets-corpus.json'].filter(Boolean);
  for (const p of tried) if (existsSync(p)) return p;
  throw new Error(`dweets-corpus.json not found; tried ${tried.join(', ')} (set DWEET_CORPUS or pass --corpus FILE)`);
}

/** The corpus: { source, count, dweets: [{ id, author, awesome_count, code }] }, checked. */
export function loadCorpus(path) {
  const j = JSON.parse(readFileSync(path, 'utf8'));
  if (!Array.isArray(j.dweets)) throw new Error(`${path}: no "dweets" list`);
  for (const d of j.dweets) {
    if (!Number.isInteger(d.id) || typeof d.code !== 'string') throw new Error(`${path}: a dweet without a whole-number id and a code string`);
  }
  return j;
}

/**
 * `k` dweets spread evenly over the corpus order (indices floor(i*len/k)): the same ids on every
 * run and machine for the same corpus, covering old and new dweets alike.
 */
export function sample(dweets, k) {
  if (!(k > 0) || k >= dweets.length) return dweets.slice();
  const out = [];
  for (let i = 0; i < k; i++) out.push(dweets[Math.floor((i * dweets.length) / k)]);
  return out;
}

/** The dweets to run: `ids` (in the order given; unknown ids are an error) or a sample of `k`. */
export function select(dweets, { ids = null, k = 0 } = {}) {
  if (ids) {
    const byId = new Map(dweets.map((d) => [d.id, d]));
    return ids.map((id) => {
      const d = byId.get(id);
      if (!d) throw new Error(`dweet ${id} is not in the corpus`);
      return d;
    });
  }
  return sample(dweets, k);
}

/** The file name of a raw frame, as `dweet capture` names it: `ID-000030.png`. */
export function frameFile(id, n) {
  return `${id}-${String(n).padStart(6, '0')}.png`;
}
