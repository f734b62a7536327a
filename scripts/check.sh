#!/usr/bin/env bash
# Every check, in CI's order. `.ci/run` installs what is missing, then calls this script;
# run it locally to see exactly what CI sees.
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '\n== %s\n' "$*"; }

step "format"
cargo fmt --all -- --check

step "clippy (native, all targets, -D warnings)"
cargo clippy --workspace --all-targets --locked -- -D warnings

step "no_std core for wasm32 (build + clippy), web app clippy for wasm32"
cargo build --locked -p tracksim-core --no-default-features --target wasm32-unknown-unknown
cargo clippy --locked -p tracksim-core --no-default-features --target wasm32-unknown-unknown -- -D warnings
cargo clippy --locked -p tracksim-web --target wasm32-unknown-unknown -- -D warnings

step "docs (-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --locked -p tracksim-core --no-deps --all-features
# the tool and the app: their private items too (broken links in their docs fail here)
RUSTDOCFLAGS="-D warnings" cargo doc --locked -p tracksim-cli -p tracksim-web --no-deps --document-private-items

step "benches compile"
cargo bench --locked -p tracksim-core --no-run

step "tests"
log=$(mktemp)
cargo test --workspace --locked 2>&1 | tee "$log"

step "independent SciPy re-implementation of the model agrees with tracksim (tests/scipy)"
/usr/bin/python3 tests/scipy/crosscheck.py target/debug/tracksim 24 | tee -a "$log"

step "Python package: pip install ./crates/python, pytest, pandas (crates/python/tests)"
python3 -m pip install --quiet --disable-pip-version-check ./crates/python pytest pandas 2>&1 | grep -v "WARNING: Running pip as the 'root' user" || true
python3 -c "import tracksim" # fails the step if the install did
TRACKSIM_CLI=target/debug/tracksim python3 -m pytest -q -p no:cacheprovider crates/python/tests | tee -a "$log"

step "wasm32 digests equal native"
bash scripts/wasm-digest.sh

step "web app: trunk release build and its size"
export PATH="$PWD/node_modules/.bin:$PATH"
trunk build --release
wasm=$(ls dist/*.wasm)
raw=$(stat -c%s "$wasm")
gz=$(gzip -9 -c "$wasm" | wc -c)
echo "wasm: $raw bytes raw, $gz bytes gzipped (limit 3 MiB = 3145728 gzipped)"
if [ "$gz" -gt 3145728 ]; then
  echo "the gzipped wasm is over 3 MiB" >&2
  exit 1
fi

step "browser test (headless Chromium, playwright-core)"
node tests/browser/app.mjs dist | tee -a "$log"

step "browser test (Firefox ESR under Xvfb, puppeteer-core)"
xvfb-run -a -s "-screen 0 1280x800x24" node tests/browser/firefox.mjs dist | tee -a "$log"

# one closing line for the whole suite (cargo prints one per test binary, the last often "0 passed")
awk '/^test result:|^browser:|^scipy cross-check:| passed in / { for (i = 1; i <= NF; i++) { if ($(i+1) ~ /^passed/) p += $i; if ($(i+1) ~ /^failed/) f += $i } }
     END { printf "\nall checks passed\ntests: %d passed, %d failed\n", p, f }' "$log"
rm -f "$log"
