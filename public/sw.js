// Offline copy of the app for static hosting. Every request is answered from the network when
// there is one (so a deploy is never hidden behind a stale copy) and stored; offline, the stored
// copy answers. On install the whole build is stored at once (precache.json, written by the
// build), so the first visit is enough even for files that page has not asked for yet. When the
// build's version differs from the one stored, the pages are told (an update is announced).
const CACHE = 'anechoic-lab';
const scope = new URL(self.registration.scope);
const at = (path) => new URL(path, scope).href;

async function storedVersion(cache) {
  const response = await cache.match(at('precache.json'));
  return response ? (await response.json()).version : null;
}

async function storeBuild() {
  const response = await fetch(at('precache.json'), { cache: 'no-store' });
  if (!response.ok) return null;
  const manifest = await response.clone().json();
  const cache = await caches.open(CACHE);
  const before = await storedVersion(cache);
  if (before !== manifest.version) {
    await cache.addAll(manifest.files.map((file) => new Request(at(file), { cache: 'no-cache' })));
    await cache.put(at('precache.json'), response);
  }
  return { before, version: manifest.version };
}

async function announce(change) {
  if (!change || change.before === null || change.before === change.version) return;
  for (const client of await self.clients.matchAll({ type: 'window' }))
    client.postMessage({ type: 'app-updated', version: change.version });
}

self.addEventListener('install', (event) => {
  event.waitUntil(storeBuild().then(() => self.skipWaiting()));
});

self.addEventListener('activate', (event) => {
  event.waitUntil(self.clients.claim());
});

self.addEventListener('message', (event) => {
  // A page that started asks whether a newer build is out than the stored one.
  if (event.data?.type === 'check-update') event.waitUntil(storeBuild().then(announce).catch(() => {}));
});

self.addEventListener('fetch', (event) => {
  const { request } = event;
  if (request.method !== 'GET' || !request.url.startsWith(scope.href)) return;
  event.respondWith(
    (async () => {
      const cache = await caches.open(CACHE);
      try {
        const response = await fetch(request, { cache: 'no-cache' });
        // precache.json is stored only with the build it lists (storeBuild), as its version mark.
        if (response.ok && request.url !== at('precache.json')) await cache.put(request, response.clone());
        return response;
      } catch (error) {
        const stored = await cache.match(request, { ignoreSearch: true });
        if (stored) return stored;
        throw error;
      }
    })(),
  );
});
