// What identifies an analysis: the core that computed it (the SHA-256 of its wasm), the fit's
// settings, and per file its name, labels, role edits and content (the SHA-256 of an own file's
// text; a demo walk is its generator's options, the generator being deterministic). Equal keys,
// equal results: the cache (analysis-cache.js) and the shipped demo analysis are looked up by it.
// Runs in the page and under Node (scripts/demo-analysis.mjs), both with globalThis.crypto.

export async function sha256Hex(data) {
  const bytes = typeof data === 'string' ? new TextEncoder().encode(data) : data;
  const digest = new Uint8Array(await crypto.subtle.digest('SHA-256', bytes));
  return Array.from(digest, (b) => b.toString(16).padStart(2, '0')).join('');
}

/** The content part of a file's key: 'demo {options}' for a demo walk, else 'sha256 <hex of its text>'. */
export function demoContent(demoOptions) {
  return `demo ${JSON.stringify(demoOptions)}`;
}

/**
 * The key of an analysis: core (sha256 of the wasm), settings (the Analyse form's; `method` only
 * chooses what is shown and is left out), files [{name, actor, style, take, roleEdits, content}].
 */
export function analysisKey({ core, settings, files }) {
  const { method: _shown, ...fit } = settings;
  const sorted = Object.fromEntries(Object.keys(fit).sort().map((k) => [k, fit[k]]));
  return sha256Hex(JSON.stringify({
    core, settings: sorted,
    files: files.map((f) => [f.name, f.actor ?? '', f.style ?? '', f.take ?? '', f.roleEdits ?? null, f.content]),
  }));
}
