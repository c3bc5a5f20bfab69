// Where a shown analysis comes from besides a live run: this browser's cache (analysis-cache.js) or
// the demo corpus's default analysis computed when the page was built (demo-analysis.json, made by
// scripts/demo-analysis.mjs). Both are looked up by the analysis's key (analysis-key.js).
import { analysisKey, demoContent, sha256Hex } from './analysis-key.js';
import { cachedAnalysis, cacheAnalysis, updateCachedAnalysis } from './analysis-cache.js';
import { fromTypedJson } from './typed-json.js';

// A page can be told not to show the precomputed demo analysis on opening (localStorage
// anechoic-lab.precomputed = off): it then opens as before it was shipped, with no results.
export const precomputedSetting = 'anechoic-lab.precomputed';
function precomputedWanted() {
  try {
    return localStorage.getItem(precomputedSetting) !== 'off';
  } catch {
    return true;
  }
}

/** The shipped demo analysis {key, settings, summary, modelText, computedAt, ...}, or null (none in this build, or unreadable). */
async function fetchShipped(base) {
  try {
    const response = await fetch(new URL('demo-analysis.json', base));
    if (!response.ok) return null;
    const entry = fromTypedJson(await response.text());
    return entry?.format === 'anechoic-lab-demo-analysis' && entry.version === 1 ? entry : null;
  } catch {
    return null; // e.g. a host that answers every path with the page
  }
}

export class AnalysisOrigin {
  #store;
  #core = null; // the SHA-256 of the session worker's wasm (its init answer)
  #shipped;

  /** store: the FileStore (its demo options and files); base: the page's URL (demo-analysis.json beside it). */
  constructor(store, base) {
    this.#store = store;
    this.#shipped = precomputedWanted() ? fetchShipped(base) : Promise.resolve(null);
  }

  setCore(core) {
    this.#core = core;
  }

  /** The key of an analysis of `files` (the store's file objects) with `settings`, or null before the core is known. */
  async keyOf(files, settings) {
    if (!this.#core) return null;
    const demo = demoContent(this.#store.demo);
    const described = await Promise.all(files.map(async (f) => ({
      name: f.name, actor: f.actor, style: f.style, take: f.take, roleEdits: f.roleEdits ?? null,
      // A file's text never changes under its id: hashed once.
      content: f.demo ? demo : `sha256 ${(f.sha256 ??= await sha256Hex(f.text))}`,
    })));
    return analysisKey({ core: this.#core, settings, files: described });
  }

  /** The shipped demo analysis when its key is `key` (origin 'shipped'), else null. */
  async shipped(key) {
    const entry = await this.#shipped;
    return entry && entry.key === key ? { ...entry, origin: 'shipped' } : null;
  }

  /** A finished analysis under `key`: this browser's cache first (origin 'cache'), then the shipped one; null if neither. */
  async lookup(key) {
    if (!key) return null;
    const cached = await cachedAnalysis(key).catch(() => null);
    return cached ? { ...cached, origin: 'cache' } : this.shipped(key);
  }

  /** Keeps a live run's results ({settings, summary, modelText, data}); failures to store are only logged. */
  save(key, entry) {
    if (key) cacheAnalysis(key, entry).catch((error) => console.warn(`analysis cache: ${error.message}`));
  }

  /** Adds a finished Fig. 1 or validation to the cached entry of `key`. */
  update(key, fields) {
    if (key) updateCachedAnalysis(key, fields).catch((error) => console.warn(`analysis cache: ${error.message}`));
  }
}
