// Offline use of a static deploy: registers the service worker (public/sw.js) in a production
// build, and announces a newer build than the one this page runs (checked at start and whenever
// the browser comes back online) with a button to reload into it.
const precacheUrl = new URL('precache.json', document.baseURI);

async function versionOf(response) {
  return response.ok ? (await response.json()).version : null;
}

function announce() {
  if (document.getElementById('app-update')) return;
  const note = document.createElement('div');
  note.id = 'app-update';
  note.setAttribute('role', 'status');
  note.style.cssText =
    'position:fixed;left:50%;top:3.5rem;transform:translateX(-50%);z-index:50;background:#2b3038;color:#e8e8e8;' +
    'border:1px solid #f2c14e;border-radius:6px;padding:0.6rem 0.9rem;font-size:1rem;display:flex;gap:0.75rem;align-items:center';
  note.textContent = 'A new version of Anechoic Lab is available (stored for offline use too).';
  const reload = document.createElement('button');
  reload.type = 'button';
  reload.textContent = 'Reload';
  reload.addEventListener('click', () => location.reload());
  note.append(reload);
  document.body.append(note);
}

export async function startOffline() {
  if (!('serviceWorker' in navigator) || !import.meta.env.PROD) return;
  // The build this page runs: fetched now, through the worker (from the network when online).
  const running = await fetch(precacheUrl, { cache: 'no-cache' }).then(versionOf, () => null);
  document.body.dataset.build = running ?? '';
  navigator.serviceWorker.addEventListener('message', ({ data }) => {
    if (data?.type === 'app-updated' && running && data.version !== running) announce();
  });
  const registration = await navigator.serviceWorker.register(new URL('sw.js', document.baseURI), { scope: './' });
  const check = () => (registration.active ?? registration.installing ?? registration.waiting)?.postMessage({ type: 'check-update' });
  await navigator.serviceWorker.ready;
  document.body.dataset.offline = 'ready';
  check();
  addEventListener('online', check);
}

startOffline().catch((error) => console.warn(`offline copy unavailable: ${error.message}`));
