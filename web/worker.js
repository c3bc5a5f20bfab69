// The only place the wasm module lives. Requests come from WasmClient (wasm-client.js).
// Every Embind object created here is deleted here; only plain values and transferable
// typed arrays leave the worker.

let moduleReady = Promise.reject(new Error('the worker was not initialised'));
moduleReady.catch(() => {});

// The wasm files sit in public/wasm, beside the page (not beside this bundled worker), so
// the page tells the worker where they are.
async function loadModule(wasmBase) {
  const wasmBinary = await (await fetch(new URL('anechoic.wasm', wasmBase))).arrayBuffer();
  const { default: createAnechoicModule } = await import(/* @vite-ignore */ new URL('anechoic.js', wasmBase).href);
  return createAnechoicModule({ wasmBinary });
}

const handlers = {
  async init({ wasmBase }) {
    moduleReady = loadModule(wasmBase);
    await moduleReady;
    return { ready: true };
  },

  // {name, text} -> {name, diagnostics, motion: {...} | null}
  async parseBvh({ name, text }) {
    const wasm = await moduleReady;
    const { motion, diagnostics } = wasm.parseBvh(text, name);
    if (!motion) return { name, diagnostics, motion: null };
    try {
      const summary = {
        jointNames: motion.jointNames(),
        parents: motion.jointParents(),
        frameCount: motion.frameCount,
        frameTime: motion.frameTime,
        positions: motion.jointPositions(),
      };
      return { name, diagnostics, motion: summary, transfer: [summary.positions.buffer, summary.parents.buffer] };
    } finally {
      motion.delete();
    }
  },
};

self.addEventListener('message', async ({ data: { id, method, args } }) => {
  const handler = handlers[method];
  try {
    if (!handler) throw new Error(`unknown worker method '${method}'`);
    const progress = (payload) => self.postMessage({ id, kind: 'progress', payload });
    const { transfer = [], ...payload } = (await handler(args, progress)) ?? {};
    self.postMessage({ id, kind: 'result', payload }, transfer);
  } catch (error) {
    self.postMessage({ id, kind: 'error', payload: error instanceof Error ? error.message : String(error) });
  }
});
