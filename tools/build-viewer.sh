#!/usr/bin/env bash
# Builds the browser viewer — crates/rotviz-web for wasm32 — into
# crates/rotviz-web/dist/rotviz-viewer.wasm, the bundle the binary writes into every .html.
# `--check` builds it and compares it with the committed file byte for byte (CI runs that, so
# the bundle never goes stale). Needs `rustup target add wasm32-unknown-unknown`; no other tool.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$(pwd)
# Its own target folder: the flags below would otherwise rebuild the host's dependencies.
target="$root/target/viewer-build"
# The module names source paths (panic locations): the same on every machine.
export RUSTFLAGS="--remap-path-prefix=$root=/rotviz --remap-path-prefix=${CARGO_HOME:-$HOME/.cargo}=/cargo"
export CARGO_TARGET_DIR="$target"
cargo build -p rotviz-web --lib --target wasm32-unknown-unknown --profile viewer --quiet
built="$target/wasm32-unknown-unknown/viewer/rotviz_web.wasm"
committed=crates/rotviz-web/dist/rotviz-viewer.wasm
if [ "${1:-}" = "--check" ]; then
  if cmp -s "$built" "$committed"; then
    echo "viewer bundle up to date ($(wc -c < "$committed") bytes)"
  else
    echo "crates/rotviz-web/dist/rotviz-viewer.wasm is stale: run tools/build-viewer.sh and commit it" >&2
    exit 1
  fi
else
  cp "$built" "$committed"
  echo "wrote $committed ($(wc -c < "$committed") bytes)"
fi
