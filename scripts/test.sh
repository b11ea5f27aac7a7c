#!/usr/bin/env bash
# Runs every test of slewsway, on a fresh Debian 12 machine too: installs what
# the tests need (the software Vulkan driver for the renderer and UI snapshot
# tests; for the browser test, web/test.sh installs chromium, playwright-core,
# the wasm target and wasm-bindgen-cli; for the Python package, a virtual
# environment in target/py-venv with maturin, pytest, gymnasium and dask from
# the Python registry), then formatting, lints (benchmarks and the Python
# package's crate included), the test suite, the Python package's tests and
# the browser test.
#
#   bash scripts/test.sh
set -euo pipefail
cd "$(dirname "$0")/.."

# --- what the tests need -----------------------------------------------------
# mesa-vulkan-drivers: lavapipe, the CPU Vulkan adapter the GPU tests render on.
# libudev-dev, pkg-config: the `gamepad` feature's gilrs links libudev.
packages=(mesa-vulkan-drivers libudev-dev pkg-config)
missing=()
for p in "${packages[@]}"; do
    dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p")
done
sudo_cmd=""
[ "$(id -u)" -eq 0 ] || sudo_cmd="sudo"
if [ "${#missing[@]}" -gt 0 ]; then
    echo "== installing ${missing[*]}"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
rustup component add rustfmt clippy >/dev/null 2>&1 || true

# A fresh machine builds each crate once: incremental state would only take
# disk (1.9 GB on a clean clone), and CI's disk is what failed at stop 29.
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"

# lavapipe warns when no XDG runtime dir is set; harmless, but noisy.
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"

# --- checks ------------------------------------------------------------------
echo "== cargo fmt --check"
cargo fmt --check
echo "== cargo clippy --all-targets -- -D warnings"
cargo clippy --all-targets --locked -- -D warnings
echo "== cargo test"
cargo test --locked
echo "== the gamepad feature (gilrs): clippy and its tests"
cargo clippy --all-targets --locked --features gamepad -- -D warnings
cargo test --locked --features gamepad --lib app::gamepad
echo "== the Python package (python/): its crate's lints, its wheel, pytest"
cargo clippy --locked -p slewsway-python -- -D warnings
venv=target/py-venv
if [ ! -x "$venv/bin/python" ] && ! python3 -m venv "$venv"; then
    # Debian's own python3 makes environments with its python3-venv package.
    rm -rf "$venv"
    $sudo_cmd apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo_cmd apt-get install -y -qq --no-install-recommends python3-venv
    python3 -m venv "$venv"
fi
"$venv/bin/pip" install -q --upgrade pip
"$venv/bin/pip" install -q "maturin>=1.9.4,<2" pytest "gymnasium>=1.0" "dask[distributed]" numpy
# Built from the target directory and profile the tests above used (the
# core is compiled once); `pip install ./python` builds the same package in
# release.
rm -rf target/wheels
"$venv/bin/maturin" build --locked --profile dev --strip -m python/Cargo.toml --out target/wheels
"$venv/bin/pip" install -q --force-reinstall --no-deps target/wheels/slewsway-*.whl
SLEWSWAY_BIN="$PWD/target/debug/slewsway" "$venv/bin/python" -m pytest -q python/tests
echo "== browser test (web/test.sh)"
bash web/test.sh
