#!/usr/bin/env bash
# The formatter check (clang-format, .clang-format) on the C++ and ESLint (eslint.config.js) on the
# JavaScript, and the core's size limits (scripts/code-size.mjs). `bash scripts/lint.sh --fix` (npm run format) rewrites the files instead of failing.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t cpp < <(git ls-files -co --exclude-standard 'wasm/*.cpp' 'wasm/*.hpp' 'tests/*.cpp' 'tests/*.hpp' 'bench/*.cpp')
if [ "${1:-}" = "--fix" ]; then
  clang-format -i "${cpp[@]}"
  npx eslint --fix .
  exit 0
fi
clang-format --dry-run --Werror "${cpp[@]}"
echo "clang-format: ${#cpp[@]} C++ files formatted"
npx eslint --max-warnings 0 .
echo "eslint: no problems"
node scripts/code-size.mjs --top 5
