#!/usr/bin/env bash
# The browser test of the web build, as scripts/test.sh runs it: installs what
# it needs when missing (Debian's chromium; playwright-core from npm, which
# never downloads a browser; the wasm target and wasm-bindgen-cli through
# web/build.sh), builds web/dist/ with the release profile, and drives headless
# chromium through it on WebGL2 and on WebGPU (web/test.mjs).
#
#   bash web/test.sh [--no-build] [--shots DIR]    # --shots: keep the screenshots
set -euo pipefail
cd "$(dirname "$0")/.."

build=1
args=()
while [ $# -gt 0 ]; do
    case "$1" in
        --no-build) build=0; shift ;;
        --shots) args+=(--shots "$2"); shift 2 ;;
        *) echo "usage: bash web/test.sh [--no-build] [--shots DIR]" >&2; exit 2 ;;
    esac
done

if ! command -v chromium >/dev/null 2>&1; then
    echo "== installing chromium (Debian)"
    sudo_cmd=""
    [ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends chromium
fi
for tool in node npm; do
    command -v "$tool" >/dev/null 2>&1 || { echo "web/test.sh: $tool (Node.js 20) is needed" >&2; exit 1; }
done

echo "== npm ci (web/: playwright-core)"
(cd web && PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 npm ci --no-audit --no-fund --loglevel=error)

if [ "$build" = 1 ]; then
    bash web/build.sh
fi

echo "== browser test (web/test.mjs): headless chromium, WebGL2 and WebGPU"
node web/test.mjs --dist web/dist "${args[@]}"
