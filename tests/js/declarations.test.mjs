// The hand-written .d.ts is the contract of the bindings: every declared module function
// must exist in the built module, and some JS test must call it.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { readFileSync, readdirSync } from 'node:fs';
import { loadWasm } from '../support/wasm.mjs';

const declarations = readFileSync(new URL('../../wasm/bindings/anechoic.d.ts', import.meta.url), 'utf8');
const moduleBlock = declarations.match(/export interface AnechoicModule \{([\s\S]*?)\n\}/)[1];
const declared = [...moduleBlock.matchAll(/^\s{2}(\w+)\(/gm)].map((m) => m[1]);
const testSources = readdirSync(new URL('.', import.meta.url))
  .filter((f) => f.endsWith('.test.mjs') && f !== 'declarations.test.mjs')
  .map((f) => readFileSync(new URL(f, import.meta.url), 'utf8'))
  .join('\n');

test('the .d.ts declares module functions', () => assert.ok(declared.length >= 4, declared.join(', ')));

test('every declared function exists in the wasm module', async () => {
  const wasm = await loadWasm();
  for (const name of declared) assert.equal(typeof wasm[name], 'function', `${name} is declared but not exported`);
});

// Emscripten's own runtime helpers, not bindings of ours.
const runtime = new Set(['flushPendingDeletes', 'count_emval_handles', 'get_first_emval', 'run', 'getInheritedInstanceCount',
  'getLiveInheritedInstances', 'setDelayFunction', 'stackSave', 'stackRestore']);

test('every bound function is declared', async () => {
  const wasm = await loadWasm();
  const bound = Object.keys(wasm).filter((k) => typeof wasm[k] === 'function' && /^[a-z]/.test(k) && !k.startsWith('dynCall_') && !runtime.has(k));
  for (const name of bound) assert.ok(declared.includes(name), `${name} is bound but missing from anechoic.d.ts`);
});

test('every declared function is called by a JS test', () => {
  for (const name of declared) assert.match(testSources, new RegExp(`\\.${name}\\(`), `no test calls ${name}()`);
});
