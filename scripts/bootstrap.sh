#!/usr/bin/env bash
# Installs what the project needs when it is missing, and nothing when it is all there.
# Debian packages by apt-get (as root, or through sudo), then the npm packages by `npm ci`.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf 'bootstrap: %s\n' "$*"; }
die() { printf 'bootstrap: error: %s\n' "$*" >&2; exit 1; }

# What each package is for: build (cmake, ninja, g++), core (Eigen, KissFFT, fast_float, nlohmann JSON),
# tests (GoogleTest; clang + compiler-rt for the fuzzer and sanitizers; clang-format for the style check), wasm (emscripten,
# whose optimiser needs Debian's acorn), browser tests (chromium).
packages=(cmake ninja-build g++ libeigen3-dev libkissfft-dev libfast-float-dev nlohmann-json3-dev libgtest-dev
          clang clang-format libclang-rt-14-dev emscripten node-acorn chromium)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ ${#missing[@]} -gt 0 ]; then
  install_line="apt-get update && apt-get install -y ${missing[*]}"
  if [ "$(id -u)" -eq 0 ]; then
    sudo=()
  elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    sudo=(sudo)
  else
    die "missing Debian packages: ${missing[*]}
  This needs root. Run, as root:
    $install_line
  then run the command again."
  fi
  say "installing Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  "${sudo[@]}" apt-get update -qq || die "apt-get update failed; run by hand: $install_line"
  "${sudo[@]}" apt-get install -y -qq "${missing[@]}" >/dev/null ||
    die "apt-get install failed; run by hand to see why: $install_line"
else
  say "Debian packages: all ${#packages[@]} present"
fi

command -v node >/dev/null 2>&1 || die "Node.js is missing (need 20.19 or newer with npm)"
node_major=$(node -p 'process.versions.node.split(".")[0]')
[ "$node_major" -ge 20 ] || die "Node.js $(node --version) is too old: Vite needs 20.19 or newer"
command -v npm >/dev/null 2>&1 || die "npm is missing (it comes with Node.js)"

# npm ci only when package-lock.json changed since the last install.
lock_hash=$(sha1sum package-lock.json | cut -d' ' -f1)
stamp=node_modules/.bootstrap-lock-sha1
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$lock_hash" ]; then
  say "npm packages: up to date"
else
  say "installing npm packages (npm ci)"
  npm ci --no-audit --no-fund --loglevel=error || die "npm ci failed (see above)"
  echo "$lock_hash" > "$stamp"
fi
