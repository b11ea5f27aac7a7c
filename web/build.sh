#!/usr/bin/env bash
# Builds the web app into web/dist/, a folder served as is (web/serve.mjs):
# index.html, slewsway.js and slewsway_bg.wasm.
#
#   bash web/build.sh                  # release (profile wasm-release): what is published and measured
#   bash web/build.sh --profile wasm-dev # seconds to rebuild after a change, 2× larger
#   bash web/build.sh --out DIR        # somewhere else than web/dist
#
# Installs what it needs when missing: the wasm32-unknown-unknown target
# (rustup) and wasm-bindgen-cli at exactly the version of wasm-bindgen in
# Cargo.lock (cargo install, a few minutes, once).
set -euo pipefail
cd "$(dirname "$0")/.."

profile=wasm-release
out=web/dist
while [ $# -gt 0 ]; do
    case "$1" in
        --profile) profile="$2"; shift 2 ;;
        --out) out="$2"; shift 2 ;;
        *) echo "usage: bash web/build.sh [--profile wasm-release|wasm-dev] [--out DIR]" >&2; exit 2 ;;
    esac
done

target=wasm32-unknown-unknown
if ! rustup target list --installed | grep -qx "$target"; then
    echo "== rustup target add $target"
    rustup target add "$target"
fi

# wasm-bindgen-cli must match the wasm-bindgen crate exactly.
version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ -z "$version" ]; then
    echo "web/build.sh: no wasm-bindgen in Cargo.lock" >&2
    exit 1
fi
if [ "$(wasm-bindgen --version 2>/dev/null | awk '{print $2}')" != "$version" ]; then
    echo "== cargo install wasm-bindgen-cli --version $version"
    # Not --locked: its lock file names a crate version this registry lacks.
    # Without default features: no TLS stack (only its test runner downloads).
    cargo install wasm-bindgen-cli --version "$version" --no-default-features --bin wasm-bindgen
fi

echo "== cargo rustc --lib --target $target --profile $profile --crate-type cdylib"
# The library is an rlib for everything else; only this build makes it a cdylib.
cargo rustc --lib --locked --target "$target" --profile "$profile" --crate-type cdylib

bindgen_flags=(--target web --no-typescript --out-name slewsway)
if [ "$profile" = wasm-release ]; then
    bindgen_flags+=(--remove-name-section --remove-producers-section)
fi
rm -rf "$out"
mkdir -p "$out"
wasm-bindgen "${bindgen_flags[@]}" --out-dir "$out" "${CARGO_TARGET_DIR:-target}/$target/$profile/slewsway.wasm"
cp web/index.html "$out/"
echo "== $out: $(du -h "$out/slewsway_bg.wasm" | cut -f1) wasm ($(gzip -9 -c "$out/slewsway_bg.wasm" | wc -c | awk '{printf "%.2f MB", $1/1e6}') gzipped)"
