#!/usr/bin/env bash
# Builds the browser demo into web/dist/: the wasm module (release), its JavaScript bindings
# and the page. Needs the wasm32 target and wasm-bindgen-cli at the lockfile's wasm-bindgen
# version (the script prints the install command if either is missing).
# Serve it with: python3 -m http.server --bind 127.0.0.1 --directory web/dist 8000
set -euo pipefail
cd "$(dirname "$0")/.."

want=$(grep -A1 '^name = "wasm-bindgen"$' Cargo.lock | sed -n 's/^version = "\(.*\)"/\1/p')
have=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have" != "$want" ]; then
  echo "wasm-bindgen $want is needed (found: ${have:-none}):" >&2
  echo "  cargo install wasm-bindgen-cli --version $want --no-default-features" >&2
  exit 1
fi
rustup target add wasm32-unknown-unknown >/dev/null 2>&1 || true

cargo build -p skydome-web --target wasm32-unknown-unknown --release
rm -rf web/dist
wasm-bindgen --target web --no-typescript --out-dir web/dist \
  "${CARGO_TARGET_DIR:-target}/wasm32-unknown-unknown/release/skydome_web.wasm"
cp web/page/index.html web/dist/
echo "web/dist: $(du -sh web/dist | cut -f1)"
