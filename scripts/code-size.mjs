// The size limits of the core (wasm/core): no file over 700 lines, no function over 120, measured
// with Universal Ctags (function start and end lines; lambdas count inside their function).
// Prints the longest functions and files; exits 1 when a limit is broken outside the exceptions
// below. `node scripts/code-size.mjs --top N` lists N of each (default 10).
import { execFileSync } from 'node:child_process';
import { readFileSync } from 'node:fs';

const MAX_FILE_LINES = 700;
const MAX_FUNCTION_LINES = 120;
// Known outliers still to be split, as a function's name or a file's path: none left (issue #14).
// An exception no longer needed is reported (not a failure).
const EXCEPTIONS = new Set([]);

const topArg = process.argv.indexOf('--top');
const top = topArg >= 0 ? Number(process.argv[topArg + 1]) : 10;

const files = execFileSync('git', ['ls-files', '-co', '--exclude-standard', 'wasm/core/*.cpp', 'wasm/core/*.hpp'], {
  encoding: 'utf8',
})
  .split('\n')
  .filter(Boolean);
const tags = execFileSync('ctags', ['--output-format=json', '--fields=+ne', '--kinds-C++=f', '--language-force=C++', '-o', '-', ...files], {
  encoding: 'utf8',
  maxBuffer: 64 * 1024 * 1024,
})
  .split('\n')
  .filter(Boolean)
  .map((line) => JSON.parse(line))
  .filter((tag) => tag._type === 'tag' && tag.end && !tag.name.startsWith('__anon'));

const functions = tags
  .map((tag) => ({ key: tag.name, where: `${tag.path}:${tag.line}`, lines: tag.end - tag.line + 1 }))
  .sort((a, b) => b.lines - a.lines);
const fileSizes = files
  .map((path) => ({ key: path, where: path, lines: readFileSync(path, 'utf8').split('\n').length - 1 }))
  .sort((a, b) => b.lines - a.lines);

const problems = [];
const used = new Set();
function check(list, limit, what) {
  for (const item of list) {
    if (item.lines <= limit) continue;
    if (EXCEPTIONS.has(item.key)) used.add(item.key);
    else problems.push(`${item.where}: ${what} of ${item.lines} lines (limit ${limit})`);
  }
}
check(functions, MAX_FUNCTION_LINES, 'function');
check(fileSizes, MAX_FILE_LINES, 'file');
const stale = [...EXCEPTIONS].filter((key) => !used.has(key));

console.log(`longest functions in wasm/core (limit ${MAX_FUNCTION_LINES} lines):`);
for (const f of functions.slice(0, top)) console.log(`  ${String(f.lines).padStart(4)}  ${f.key}  ${f.where}`);
console.log(`largest files in wasm/core (limit ${MAX_FILE_LINES} lines):`);
for (const f of fileSizes.slice(0, top)) console.log(`  ${String(f.lines).padStart(4)}  ${f.where}`);
for (const key of stale) console.log(`note: ${key} is within the limits now: delete it from EXCEPTIONS in scripts/code-size.mjs`);
if (problems.length) {
  console.error(`code size: ${problems.length} problem(s)\n  ${problems.join('\n  ')}`);
  process.exit(1);
}
console.log(`code size: within limits (${EXCEPTIONS.size} listed exceptions)`);
