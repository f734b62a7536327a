#!/usr/bin/env bash
# Installs what building and serving the web app needs, only where it is missing (each tool's
# version is checked first): the wasm32 target, trunk 0.21.14, wasm-bindgen-cli at the version in
# Cargo.lock, and (from package-lock.json) wasm-opt of binaryen 132, playwright-core and
# puppeteer-core. Nothing is
# downloaded from outside the package registries; trunk is pinned to these tools in Trunk.toml and
# never downloads its own.
set -euo pipefail
cd "$(dirname "$0")/.."

rustup target list --installed | grep -qx wasm32-unknown-unknown || rustup target add wasm32-unknown-unknown

if ! trunk --version 2>/dev/null | grep -q '0\.21\.14'; then
  echo "setup-web: installing trunk 0.21.14 (about 9 minutes)"
  cargo install --locked trunk@0.21.14
fi

wbg=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if ! wasm-bindgen --version 2>/dev/null | grep -q "$wbg"; then
  echo "setup-web: installing wasm-bindgen-cli $wbg"
  cargo install wasm-bindgen-cli --version "$wbg"
fi

if ! command -v npm >/dev/null 2>&1; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq && apt-get install -y -qq nodejs npm >/dev/null
fi
if ! node_modules/.bin/wasm-opt --version 2>/dev/null | grep -q 'version 132' || [ ! -d node_modules/playwright-core ] || [ ! -d node_modules/puppeteer-core ]; then
  npm ci --no-audit --no-fund
fi
