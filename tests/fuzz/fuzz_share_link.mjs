// A bounded mutation fuzzer for the share-link decoder (web/exports/share-link.js), which reads the
// fragment of a link someone sent: untrusted input. (libFuzzer's Node port, Jazzer.js, ships a
// binary that needs glibc 2.38; Debian 12 has 2.36, so this is a seeded mutation fuzzer instead:
// no coverage guidance.) Inputs are made from seed links by byte flips, interesting bytes, huge
// varints, truncation, duplication and splices, either of the decoded bytes (version byte, state
// JSON, packed model, deflated and encoded here so the input gets past the inflate step) or of the
// fragment's text. The decoder must return a state whose model is a text, or throw an Error
// with one of its documented reasons, within 5 s and a 512 MB heap; anything else is a finding,
// saved to the artifacts folder. Inputs run in a child process, watched by the parent (an
// out-of-memory kills only the child, which is started again).
//   node tests/fuzz/fuzz_share_link.mjs SECONDS ARTIFACT_DIR [SEED]
import { fork } from 'node:child_process';
import { fileURLToPath } from 'node:url';
import { mkdirSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

const documented = /^the share link is (damaged|of version)/;

async function serveInputs() {
  const { readShareLink } = await import('../../web/exports/share-link.js');
  const { deflateSync } = await import('fflate');
  const toBase64Url = (bytes) => Buffer.from(bytes).toString('base64').replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
  process.on('message', ({ kind, bytes }) => {
    const hash = kind === 'text' ? `#share=${Buffer.from(bytes).toString('latin1')}` : `#share=${toBase64Url(deflateSync(bytes))}`;
    let verdict = 'ok';
    try {
      const state = readShareLink(hash);
      // The model text is checked by the model reader the page hands it to, not here.
      if (state === null || typeof state !== 'object' || typeof state.model !== 'string') verdict = `decoded a state without a model text: ${String(JSON.stringify(state)).slice(0, 200)}`;
    } catch (error) {
      if (!(error instanceof Error && documented.test(error.message))) verdict = `undocumented error: ${error?.name}: ${error?.message}`.slice(0, 300);
    }
    process.send(verdict);
  });
  process.send('ready');
}

// xorshift32: the same inputs for the same seed.
function random(seed) {
  let s = seed >>> 0 || 1;
  return (n) => {
    s ^= s << 13; s >>>= 0; s ^= s >>> 17; s ^= s << 5; s >>>= 0;
    return s % n;
  };
}

const interesting = [0, 1, 2, 3, 9, 0x7f, 0x80, 0xff, 0x7b, 0x22, 0x5d, 0x7d, 0x2c];
const hugeVarint = [0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x0f];
// A count or width of 2^10..2^40 as the packed model writes it (zig-zag varint): past the data, not past an array's limit.
function varint(v) {
  const out = [];
  for (let z = 2 * v; ; z = Math.floor(z / 128)) {
    if (z < 128) return [...out, z];
    out.push((z % 128) | 128);
  }
}

function mutate(seedBytes, pick, pool) {
  let b = Array.from(seedBytes);
  for (let m = 1 + pick(4); m > 0; m--) {
    const at = pick(b.length + 1);
    switch (pick(8)) {
      case 0: b[at % b.length] ^= 1 << pick(8); break;
      case 1: b[at % b.length] = interesting[pick(interesting.length)]; break;
      case 2: b.splice(at, 0, ...(pick(2) ? hugeVarint.slice(0, 1 + pick(hugeVarint.length)) : varint(2 ** (10 + pick(31))))); break;
      case 3: b = b.slice(0, at); break;
      case 4: b.splice(at, 1 + pick(16)); break;
      case 5: { const from = pick(b.length); b.splice(at, 0, ...b.slice(from, from + 1 + pick(64))); break; }
      case 6: { const other = pool[pick(pool.length)]; const from = pick(other.length); b.splice(at, pick(32), ...other.slice(from, from + 1 + pick(256))); break; }
      default: b[at % b.length] = pick(256);
    }
    if (!b.length) b = [pick(256)];
  }
  return Uint8Array.from(b);
}

async function main() {
  const [seconds = '60', artifacts = 'build/fuzz-artifacts-share-link', seedArg = '1'] = process.argv.slice(2);
  mkdirSync(artifacts, { recursive: true });
  const { loadWasm, smallDemoModelJson } = await import('../support/wasm.mjs');
  const { makeShareLink } = await import('../../web/exports/share-link.js');
  const { inflateSync } = await import('fflate');
  const model = smallDemoModelJson(await loadWasm());
  const link = makeShareLink({ model, styles: { angry: 0.5 }, view: { display: 'points', speed: 1 } }, 'http://localhost/');
  const fragment = link.slice(link.indexOf('#share=') + 7);
  const inner = inflateSync(Buffer.from(fragment.replace(/-/g, '+').replace(/_/g, '/'), 'base64'));
  const seeds = {
    bytes: [inner, new TextEncoder().encode(JSON.stringify({ v: 1, model: '{"format": "anechoic-lab-model"}', styles: { angry: 1 } })), Uint8Array.of(2, 0, 0, 0, 2, 123, 125, 0)],
    text: [new TextEncoder().encode(fragment)],
  };
  const pool = [...seeds.bytes, ...seeds.text];
  const pick = random(Number(seedArg));
  const deadline = Date.now() + Number(seconds) * 1000;
  const counts = { executions: 0, findings: 0, distinct: 0, hangs: 0, crashes: 0 };
  const seen = new Set();
  const start = () => new Promise((resolve) => {
    const w = fork(fileURLToPath(import.meta.url), ['--child'], { execArgv: ['--max-old-space-size=512'], serialization: 'advanced', stdio: ['ignore', 'ignore', 'ignore', 'ipc'] });
    w.once('message', () => resolve(w));
  });
  let child = await start();
  // One artifact per kind of finding (the message without its numbers and quoted text).
  const save = (kind, bytes, why) => {
    counts.findings++;
    const key = why.replace(/\d+/g, 'N').replace(/"[^"]*"/g, '""').slice(0, 80);
    if (seen.has(key)) return;
    seen.add(key);
    counts.distinct++;
    const name = join(artifacts, `${kind}-${counts.distinct}`);
    writeFileSync(name, bytes);
    writeFileSync(`${name}.txt`, `${why}\n`);
    console.log(`finding ${counts.findings}: ${why} (${name})`);
  };
  while (Date.now() < deadline) {
    const kind = pick(5) === 0 ? 'text' : 'bytes';
    const bytes = mutate(seeds[kind][pick(seeds[kind].length)], pick, pool);
    const verdict = await new Promise((resolve) => {
      const timer = setTimeout(() => resolve('hang: no answer within 5 s'), 5000);
      const onExit = (code, signal) => resolve(`crash: the decoding process ended (${code ?? signal}), e.g. out of memory`);
      child.once('exit', onExit);
      child.once('message', (v) => { clearTimeout(timer); child.off('exit', onExit); resolve(v); });
      child.send({ kind, bytes });
    });
    counts.executions++;
    if (verdict !== 'ok') {
      save(kind, bytes, verdict);
      if (verdict.startsWith('hang') || verdict.startsWith('crash')) {
        counts[verdict.startsWith('hang') ? 'hangs' : 'crashes']++;
        child.kill('SIGKILL');
        child = await start();
      }
    }
  }
  child.kill();
  console.log(JSON.stringify({ fuzz: 'share_link', seconds: Number(seconds), seed: Number(seedArg), ...counts }));
  process.exitCode = counts.findings ? 1 : 0;
}

if (process.argv[2] === '--child') await serveInputs();
else await main();
