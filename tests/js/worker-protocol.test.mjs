// The worker protocol's one list of methods (web/worker-protocol.js): the page's client refuses a
// misspelt method at the call, a worker whose handlers differ from its list refuses to start, and
// the two workers' handlers match their lists (checked on the real modules' sources).
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { WasmClient } from '../../web/wasm-client.js';
import { sessionMethods, sweepMethods, stimulusMethods, checkHandlers, serve } from '../../web/worker-protocol.js';

class FakeWorker extends EventTarget {
  posted = [];
  postMessage(message) {
    this.posted.push(message);
  }
  terminate() {}
}

test('a call to a method not in the list throws at once and posts nothing', () => {
  const worker = new FakeWorker();
  const client = new WasmClient(worker, sessionMethods);
  assert.throws(() => client.call('synthCycel', {}), /unknown worker method 'synthCycel'/);
  assert.equal(worker.posted.length, 0);
  client.call('synthCycle', { framesPerCycle: 90 });
  assert.deepEqual(worker.posted.map((m) => m.method), ['synthCycle']);
  assert.throws(() => new WasmClient(worker), /method list/);
});

test('serve refuses handlers that differ from the method list, naming the difference', () => {
  const scope = new FakeWorker();
  const handlers = Object.fromEntries(sweepMethods.map((m) => [m, async () => ({})]));
  assert.doesNotThrow(() => checkHandlers(sweepMethods, handlers));
  const { sweep, ...missing } = handlers;
  assert.ok(sweep);
  assert.throws(() => serve(sweepMethods, missing, scope), /missing sweep/);
  assert.throws(() => serve(sweepMethods, { ...handlers, swep: async () => ({}) }, scope), /not in the method list swep/);
});

test('serve answers a listed method with its result and an unknown one with an error', async () => {
  const scope = new FakeWorker();
  serve(sweepMethods, {
    init: async () => ({ ready: true }),
    sweep: async (args, progress) => { progress({ cell: 1 }); return { rows: [args.n] }; },
    restart: async () => ({ fit: null }),
    emotionCvFolds: async () => ({ folds: null }),
    validate: async () => ({ validation: { done: false } }),
    validationCells: async () => ({ count: 0, reason: '' }),
    validationCell: async () => ({ cell: null }),
  }, scope);
  const reply = async (data) => {
    scope.posted.length = 0;
    scope.dispatchEvent(Object.assign(new Event('message'), { data }));
    await new Promise((r) => setTimeout(r, 0));
    return [...scope.posted];
  };
  assert.deepEqual(await reply({ id: 1, method: 'sweep', args: { n: 3 } }),
    [{ id: 1, kind: 'progress', payload: { cell: 1 } }, { id: 1, kind: 'result', payload: { rows: [3] } }]);
  assert.deepEqual(await reply({ id: 2, method: 'nope', args: {} }), [{ id: 2, kind: 'error', payload: "unknown worker method 'nope'" }]);
});

test('each worker module serves its own list, and every method the page calls is in it', () => {
  const source = (file) => readFileSync(new URL(`../../web/${file}`, import.meta.url), 'utf8');
  assert.match(source('worker.js'), /serve\(sessionMethods, handlers\)/);
  assert.match(source('sweep-worker.js'), /serve\(sweepMethods, \{/);
  // The session worker's handler names, as written in worker.js, are exactly the list.
  const handlerBlock = source('worker.js').split('const handlers = {')[1];
  const names = [...handlerBlock.matchAll(/^ {2}async (\w+)\(/gm)].map((m) => m[1]);
  assert.deepEqual([...names].sort(), [...sessionMethods].sort());
  const studioBlock = source('studio/stimulus-worker.js').split('const handlers = {')[1];
  assert.match(source('studio/stimulus-worker.js'), /serve\(stimulusMethods, handlers\)/);
  assert.deepEqual([...studioBlock.matchAll(/^ {2}async (\w+)\(/gm)].map((m) => m[1]).sort(), [...stimulusMethods].sort());
  // Every .call('name' in the page's modules names a method of one of the lists.
  const files = readdirSync(new URL('../../web/', import.meta.url), { recursive: true }).filter((f) => f.endsWith('.js'));
  const called = files.flatMap((f) => [...source(f).matchAll(/\.call\('(\w+)'/g)].map((m) => m[1]));
  assert.ok(called.length > 20, `${called.length} calls found`);
  for (const method of called) assert.ok([sessionMethods, sweepMethods, stimulusMethods].some((list) => list.includes(method)), method);
});
