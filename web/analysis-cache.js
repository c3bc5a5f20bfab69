// Finished analyses in IndexedDB, by analysisKey (analysis-key.js): re-running an analysis of the
// same files with the same settings, or reopening the page, shows it at once ("from cache"), with a
// live re-run one click away. The newest `keep` entries stay; older ones are dropped.
import { createStore, get, set, del } from 'idb-keyval';

const keep = 8;
let db = null;
const store = () => (db ??= createStore('anechoic-lab-analyses', 'analyses'));

/** The entry {key, savedAt, settings, summary, modelText, sweep, validation} saved under `key`, or undefined. */
export async function cachedAnalysis(key) {
  return get(`analysis:${key}`, store());
}

/** Saves `entry` under `key` (replacing an older one) and drops the oldest beyond `keep`. */
export async function cacheAnalysis(key, entry) {
  const index = ((await get('index', store())) ?? []).filter((k) => k !== key);
  index.push(key);
  await set(`analysis:${key}`, { ...entry, key, savedAt: entry.savedAt ?? new Date().toISOString() }, store());
  for (const old of index.splice(0, Math.max(0, index.length - keep))) await del(`analysis:${old}`, store());
  await set('index', index, store());
}

/** Adds fields (a finished Fig. 1, the validation) to the entry under `key`, if it is still cached. */
export async function updateCachedAnalysis(key, fields) {
  const entry = await cachedAnalysis(key);
  if (entry) await set(`analysis:${key}`, { ...entry, ...fields }, store());
}
