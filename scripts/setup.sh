#!/usr/bin/env bash
# Installs what the build and the tests need, when it is missing: the wasm32
# target, the wasm-bindgen CLI at the exact version Cargo.lock pins, wasm-pack,
# the npm packages (every devDependency at its pinned version), the reference
# simulator's Python venv (reference/.venv, from reference/requirements.txt via
# PyPI), with --browser Debian's chromium, with --parallel Debian's GNU parallel
# (npm test runs docs/sharding.md's job-array line with it) and with --slurm
# Debian's slurm-wlm and munge (scripts/slurm-check.sh runs docs/sharding.md's
# Slurm array script on this machine with them). Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

say() { printf '[setup] %s\n' "$*"; }
fail() { printf '[setup] ERROR: %s\n' "$*" >&2; exit 1; }

browser=false
parallel=false
slurm=false
for flag in "$@"; do
  case "$flag" in
    --browser) browser=true ;;
    --parallel) parallel=true ;;
    --slurm) slurm=true ;;
    *) fail "unknown option '$flag': the options are --browser, --parallel and --slurm" ;;
  esac
done

# Installs the Debian package $1 (for what $2 says), as root or through sudo.
debian_install() {
  say "installing Debian's $1 for $2"
  if [ "$(id -u)" = 0 ]; then
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$1" >/dev/null \
      || fail "apt-get could not install $1"
  elif command -v sudo >/dev/null; then
    sudo apt-get update -qq && sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$1" >/dev/null \
      || fail "apt-get could not install $1"
  else
    fail "$1 is missing and this user cannot install it: run 'apt-get install $1' as root"
  fi
}

command -v cargo >/dev/null || fail "cargo is not on PATH: install Rust (rustup) first"
command -v npm >/dev/null || fail "npm is not on PATH: install Node.js 20 or later first"

if ! rustup target list --installed 2>/dev/null | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown || fail "rustup could not add wasm32-unknown-unknown"
fi

# wasm-pack uses a wasm-bindgen on PATH only if its version is the crate's exact one;
# otherwise it tries a download that this network refuses.
want=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
[ -n "$want" ] || fail "Cargo.lock does not pin wasm-bindgen"
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  say "installing wasm-bindgen-cli $want (found '${have:-none}'; takes a few minutes)"
  # Without --locked: the CLI's own lock file names a version the registry no longer has.
  cargo install wasm-bindgen-cli --version "$want" || fail "cargo install wasm-bindgen-cli $want failed"
fi

if ! command -v wasm-pack >/dev/null; then
  say "installing wasm-pack 0.15.1 (takes a few minutes)"
  cargo install wasm-pack --version 0.15.1 --locked || fail "cargo install wasm-pack failed"
fi

# npm ci (about 15 s) only when a devDependency of package.json is missing or at
# another version than the one pinned there (lighthouse, added later, included).
if ! node -e '
  const fs = require("fs");
  const pins = JSON.parse(fs.readFileSync("package.json", "utf8")).devDependencies;
  const off = Object.entries(pins).filter(([name, pin]) => {
    try { return JSON.parse(fs.readFileSync(`node_modules/${name}/package.json`, "utf8")).version !== pin; } catch { return true; }
  });
  if (off.length) { console.log(`[setup] npm packages missing or at another version: ${off.map(([n, p]) => `${n} ${p}`).join(", ")}`); process.exit(1); }
'; then
  say "installing npm packages"
  if [ -f package-lock.json ]; then npm ci --no-audit --no-fund; else npm install --no-audit --no-fund; fi
fi

# The reference simulator's venv, made again whenever requirements.txt changes.
venv=reference/.venv
if [ ! -x "$venv/bin/python" ] || ! cmp -s reference/requirements.txt "$venv/requirements.txt"; then
  say "installing the reference simulator's Python packages into $venv (numpy, scipy from PyPI)"
  command -v python3 >/dev/null || fail "python3 is not on PATH: install Python 3.11 or later for the reference simulator"
  python3 -c 'import sys; sys.exit(sys.version_info < (3, 11))' \
    || fail "python3 is $(python3 --version 2>&1 | cut -d" " -f2); the reference simulator's pinned numpy and scipy need 3.11 or later"
  rm -rf "$venv"
  python3 -m venv "$venv" \
    || fail "python3 -m venv failed: on Debian or Ubuntu install the python3-venv package"
  "$venv/bin/pip" install --quiet --disable-pip-version-check -r reference/requirements.txt \
    || fail "pip could not install reference/requirements.txt from PyPI (no network, or a proxy refuses it)"
  cp reference/requirements.txt "$venv/requirements.txt"
fi

if $browser && ! command -v chromium >/dev/null; then
  debian_install chromium "the browser tests"
fi
if $parallel && ! command -v parallel >/dev/null; then
  debian_install parallel "the job-array check (docs/sharding.md)"
fi
# slurm-wlm brings slurmctld, slurmd and the client commands; munge authenticates them.
if $slurm && ! command -v munged >/dev/null; then
  debian_install munge "the Slurm check (scripts/slurm-check.sh)"
fi
if $slurm && ! { command -v slurmctld && command -v slurmd && command -v sbatch; } >/dev/null; then
  debian_install slurm-wlm "the Slurm check (scripts/slurm-check.sh)"
fi
say "toolchain ready"
