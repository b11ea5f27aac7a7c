#!/usr/bin/env bash
# Size and start-up of the web build against a bare eframe app (web/bare)
# built the same way in the same run: the .wasm raw and gzipped, and the time
# to the first painted frame in headless chromium, on WebGL2 and WebGPU.
#
#   bash scripts/wasm-size.sh [--profile wasm-release] [--runs 5]
#
# Needs what web/build.sh and the browser test need (chromium, node, npm ci in web/).
set -euo pipefail
cd "$(dirname "$0")/.."

profile=wasm-release
runs=5
while [ $# -gt 0 ]; do
    case "$1" in
        --profile) profile="$2"; shift 2 ;;
        --runs) runs="$2"; shift 2 ;;
        *) echo "usage: bash scripts/wasm-size.sh [--profile P] [--runs N]" >&2; exit 2 ;;
    esac
done

# Both must be built with the same profile: web/bare keeps a copy of it.
section() { awk -v s="[profile.$profile]" '$0 == s { on = 1; next } /^\[/ { on = 0 } on && NF && !/^#/' "$1"; }
if [ "$(section Cargo.toml)" != "$(section web/bare/Cargo.toml)" ]; then
    echo "scripts/wasm-size.sh: [profile.$profile] differs between Cargo.toml and web/bare/Cargo.toml" >&2
    exit 1
fi

target_dir="${CARGO_TARGET_DIR:-$PWD/target}"
out="$target_dir/web-size"
rm -rf "$out"

bash web/build.sh --profile "$profile" --out "$out/slewsway"

echo "== the bare eframe app (web/bare), with slewsway's Cargo.lock and target folder"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r web/bare/Cargo.toml web/bare/src "$tmp/"
cp Cargo.lock "$tmp/"
CARGO_TARGET_DIR="$target_dir" cargo build --manifest-path "$tmp/Cargo.toml" \
    --target wasm32-unknown-unknown --profile "$profile"
bindgen_flags=(--target web --no-typescript --out-name slewsway)
if [ "$profile" = wasm-release ]; then
    bindgen_flags+=(--remove-name-section --remove-producers-section)
fi
wasm-bindgen "${bindgen_flags[@]}" --out-dir "$out/bare" \
    "$target_dir/wasm32-unknown-unknown/$profile/bare_web.wasm"
cp web/index.html "$out/bare/"

[ -d web/node_modules/playwright-core ] || (cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund)
node web/first-frame.mjs --runs "$runs" "slewsway=$out/slewsway" "bare=$out/bare"
