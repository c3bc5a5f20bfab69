// Loads the real wasm build (public/wasm) under Node: 3.1.6 cannot fetch a path, so the
// bytes are passed as wasmBinary.
import { readFileSync } from 'node:fs';
import { fileURLToPath } from 'node:url';

const wasmDir = fileURLToPath(new URL('../../public/wasm/', import.meta.url));

export async function loadWasm() {
  const { default: createAnechoicModule } = await import(`${wasmDir}anechoic.js`);
  return createAnechoicModule({ wasmBinary: readFileSync(`${wasmDir}anechoic.wasm`) });
}

export const sharedData = fileURLToPath(new URL('../../../shared/data/', import.meta.url));
