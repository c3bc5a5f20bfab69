// The session (files, labels, settings, results) in IndexedDB, so a reload finds it again.
import { get, set, del } from 'idb-keyval';

const key = 'anechoic-lab-session';
export const sessionVersion = 1;

export async function loadSession() {
  const session = await get(key);
  return session?.version === sessionVersion ? session : null;
}

export async function saveSession(session) {
  await set(key, { ...session, version: sessionVersion });
}

export async function clearSession() {
  await del(key);
}
