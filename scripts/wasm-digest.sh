#!/usr/bin/env bash
# Bit-identity check: the golden runs computed by the no_std core compiled to wasm32 (run by node)
# must give the same digests as the native build.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build -q --release -p tracksim-wasm-check --target wasm32-unknown-unknown
native=$(cargo run -q --release -p tracksim-cli -- digest)
wasm=$(node scripts/wasm-digest.mjs target/wasm32-unknown-unknown/release/tracksim_wasm_check.wasm)
echo "native: $(echo $native)"
echo "wasm:   $(echo $wasm)"
if [ "$native" != "$wasm" ]; then
  echo "wasm-digest: native and wasm32 runs differ" >&2
  exit 1
fi
echo "wasm-digest: native and wasm32 agree to the bit"
