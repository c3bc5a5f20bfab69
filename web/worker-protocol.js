// The worker side of WasmClient's protocol: {id, method, args} in; progress messages, then a
// result or an error, out. A handler returns a plain object; its `transfer` list is moved, not copied.
export function serve(handlers) {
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
}

// The wasm files sit in public/wasm, beside the page (not beside a bundled worker), so the
// page tells each worker where they are.
export async function loadModule(wasmBase) {
  const wasmBinary = await (await fetch(new URL('anechoic.wasm', wasmBase))).arrayBuffer();
  const { default: createAnechoicModule } = await import(/* @vite-ignore */ new URL('anechoic.js', wasmBase).href);
  return createAnechoicModule({ wasmBinary });
}
