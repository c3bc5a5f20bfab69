// The page's pool of idle sweep workers (web/worker-pool.js): workers given back are taken again
// (no new one started), warm() starts workers ahead that take() then hands out, and clear() ends them.
import { test } from 'node:test';
import assert from 'node:assert/strict';
import { WorkerPool } from '../../web/worker-pool.js';

function fakeSpawner() {
  const made = [];
  const spawn = async () => {
    await new Promise((resolve) => setTimeout(resolve, 5));
    const worker = { id: made.length, terminated: false, terminate() { this.terminated = true; } };
    made.push(worker);
    return worker;
  };
  return { made, spawn };
}

test('given-back workers are taken again, warm() starts them ahead, clear() terminates them', async () => {
  const { made, spawn } = fakeSpawner();
  const pool = new WorkerPool(spawn);
  const [a, b] = await Promise.all([pool.take(), pool.take()]);
  assert.equal(made.length, 2);
  pool.give([a, b, a]);
  assert.equal(pool.idle, 2, 'a worker given twice is kept once');
  assert.deepEqual(await Promise.all([pool.take(), pool.take()]), [a, b]);
  assert.equal(made.length, 2, 'a new worker was started though two were idle');
  // warm(3) with none idle: three start; taken while starting, they are not also made idle.
  pool.warm(3);
  const c = await pool.take();
  assert.equal(made.length >= 1 + 2, true);
  await new Promise((resolve) => setTimeout(resolve, 20));
  assert.equal(made.length, 5, 'warm(3) started other than 3 workers');
  assert.equal(pool.idle, 2);
  pool.warm(2);
  assert.equal(made.length, 5, 'warm() started a worker though enough were idle');
  const [d, e] = [await pool.take(), await pool.take()];
  assert.deepEqual(new Set([c.id, d.id, e.id]), new Set([2, 3, 4]));
  pool.give([d]);
  pool.warm(2);
  pool.clear();
  await new Promise((resolve) => setTimeout(resolve, 20));
  assert.equal(pool.idle, 0);
  assert.ok(d.terminated && made[5].terminated, 'clear() left a worker running');
  assert.ok(!e.terminated, 'clear() ended a worker in use');
});
