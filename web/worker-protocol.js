// The worker side of WasmClient's protocol: {id, method, args} in; progress messages, then a
// result or an error, out. A handler returns a plain object; its `transfer` list is moved, not copied.
// Each worker's methods are listed once here; both sides check against the list, so a misspelt
// method fails at once (in the page at the call, in the worker when it starts) rather than as a
// late "unknown method" reply.

/** The session worker (worker.js): files, analysis, synthesis model. */
export const sessionMethods = Object.freeze([
  'init', 'addFile', 'loadDemo', 'analyse', 'loadModel', 'synthCycle', 'synthBvh', 'synthCsv', 'synthMotion', 'compareTrial',
  'gaitSummary', 'datasetMatrix', 'emotionTrials', 'modelJson', 'lockEffect', 'forgetResults', 'removeFile', 'clearFiles', 'motionForViewer', 'labelFiles',
]);

/** The stimulus studio's worker (studio/stimulus-worker.js): one StimulusStudio per model. */
export const stimulusMethods = Object.freeze(['init', 'setModel', 'count', 'expand', 'make', 'reset', 'manifest', 'openManifest']);

/** The background sweep worker (sweep-worker.js). */
export const sweepMethods = Object.freeze(['init', 'sweep', 'restart', 'emotionCvFolds', 'validate', 'validationCells', 'validationCell']);

/** Throws unless `handlers` has exactly the methods of `methods` (names the missing and the extra ones). */
export function checkHandlers(methods, handlers) {
  const missing = methods.filter((m) => typeof handlers[m] !== 'function');
  const extra = Object.keys(handlers).filter((m) => !methods.includes(m));
  if (missing.length || extra.length) {
    throw new Error(`worker handlers do not match the protocol: ${[
      missing.length ? `missing ${missing.join(', ')}` : '', extra.length ? `not in the method list ${extra.join(', ')}` : '',
    ].filter(Boolean).join('; ')}`);
  }
}

export function serve(methods, handlers, scope = self) {
  checkHandlers(methods, handlers);
  scope.addEventListener('message', async ({ data: { id, method, args } }) => {
    try {
      if (!methods.includes(method)) throw new Error(`unknown worker method '${method}'`);
      const progress = (payload) => scope.postMessage({ id, kind: 'progress', payload });
      const { transfer = [], ...payload } = (await handlers[method](args, progress)) ?? {};
      scope.postMessage({ id, kind: 'result', payload }, transfer);
    } catch (error) {
      scope.postMessage({ id, kind: 'error', payload: error instanceof Error ? error.message : String(error) });
    }
  });
}

// The wasm files sit in public/wasm, beside the page (not beside a bundled worker), so the
// page tells each worker where they are.
export async function fetchCore(wasmBase) {
  return (await fetch(new URL('anechoic.wasm', wasmBase))).arrayBuffer();
}

export async function loadModule(wasmBase, wasmBinary = null) {
  wasmBinary ??= await fetchCore(wasmBase);
  const { default: createAnechoicModule } = await import(/* @vite-ignore */ new URL('anechoic.js', wasmBase).href);
  return createAnechoicModule({ wasmBinary });
}
