#!/usr/bin/env bash
# Frame rate of the app against a bare eframe window, in the same run.
#
#   bash scripts/app-fps.sh [SECONDS]      (default 10 s of counting per window)
#
# Both windows are 1280×720, wgpu, without vsync, under the same X server: the
# app plays the paper preset with every plot open; the bare window
# (benches/app_fps_bare.rs) draws an empty panel. Each counts its frames over
# SECONDS after a 2 s warm-up, and (on Linux) the CPU time it used meanwhile:
# frames per CPU-second compare the cost of a frame even when other work
# shares the machine, which makes the wall-clock rates noisy. Without a
# $DISPLAY an Xvfb server is started
# (Debian: apt-get install xvfb), so on a machine without a GPU both render on
# lavapipe (mesa-vulkan-drivers). The target is app ≥ 0.6 × bare. Then the
# cost of live input: a scripted operator live, against its track replayed.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds="${1:-10}"

xvfb_pid=""
cleanup() { [ -n "$xvfb_pid" ] && kill "$xvfb_pid" 2>/dev/null || true; }
trap cleanup EXIT
if [ -z "${DISPLAY:-}" ]; then
    display=":$(( 90 + RANDOM % 9 ))"
    Xvfb "$display" -screen 0 1600x900x24 -nolisten tcp >/dev/null 2>&1 &
    xvfb_pid=$!
    export DISPLAY="$display"
    sleep 1
fi
export XDG_RUNTIME_DIR="${XDG_RUNTIME_DIR:-/tmp}"

cargo build --release --locked --quiet
cargo bench --locked --quiet --bench app_fps_bare --no-run 2>/dev/null

bare_out=$(cargo bench --locked --quiet --bench app_fps_bare -- "$seconds" 2>/dev/null | grep fps)
app_out=$(target/release/slewsway app --fps "$seconds" 2>/dev/null | grep fps)
# Live input: a scripted operator (task-paper: slew, hoist and trolley, one
# lever moved every 0.25 s) driving live, against the same operator's track
# replayed as prescribed motions: the same motion, without the live input.
# The tower crane (lattice, shadows): target >= 0.5 x bare.
tower_out=$(target/release/slewsway app --preset tower-crane --fps "$seconds" 2>/dev/null | grep fps)
idle_out=$(target/release/slewsway app --preset task-paper --fps "$seconds" --fps-replay 2>/dev/null | grep fps)
input_out=$(target/release/slewsway app --preset task-paper --fps "$seconds" --fps-input 2>/dev/null | grep fps)
echo "$bare_out"
echo "$app_out"
echo "tower crane:    $tower_out"
echo "replayed track: $idle_out"
echo "live input:     $input_out"
field() { echo "$1" | grep -oE "[0-9]+\.[0-9]+ $2" | cut -d' ' -f1; }
awk -v a="$(field "$app_out" fps)" -v b="$(field "$bare_out" fps)" \
    -v ac="$(field "$app_out" frames)" -v bc="$(field "$bare_out" frames)" 'BEGIN {
    r = a / b
    printf "ratio app / bare, frames per wall second: %.2f (target >= 0.60: %s)\n", r, (r >= 0.6 ? "met" : "NOT met")
    if (ac != "" && bc != "") {
        c = ac / bc
        printf "ratio app / bare, frames per CPU-second:  %.2f (the cost of a frame; steady on a busy machine)\n", c
    }
}'
awk -v a="$(field "$tower_out" fps)" -v b="$(field "$bare_out" fps)" 'BEGIN {
    r = a / b
    printf "ratio tower crane / bare, frames per wall second: %.2f (target >= 0.50: %s)\n", r, (r >= 0.5 ? "met" : "NOT met")
}'
awk -v a="$(field "$input_out" fps)" -v b="$(field "$idle_out" fps)" \
    -v ac="$(field "$input_out" frames)" -v bc="$(field "$idle_out" frames)" 'BEGIN {
    printf "ratio live input / replayed track, frames per wall second: %.2f\n", a / b
    if (ac != "" && bc != "") printf "ratio live input / replayed track, frames per CPU-second:  %.2f\n", ac / bc
}'
