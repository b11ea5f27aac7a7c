#!/usr/bin/env bash
# No slow crane (issue 19): builds the release binary and runs COUNT random
# valid machines of the parameter table (2000 unless given; every drive,
# hoist, trolley, drag and shaper) and the cases once found slow or refused
# through `slewsway simulate` for 600 s each; prints the failures, the runs
# over a second, the median and the slowest.
#
#   bash scripts/random-machines.sh [COUNT] [SEED] [THREADS]
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --locked
cargo run --release --locked --example random_machines -- "${1:-2000}" "${2:-19}" ${3:+"$3"}
