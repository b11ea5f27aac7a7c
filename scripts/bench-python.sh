#!/usr/bin/env bash
# The Python package's benchmarks (python/benches/bench.py): installs the
# package as a newcomer would (`pip install ./python`, a release build) into
# target/py-bench, with Gymnasium, and prints each figure with its baseline
# measured in the same run.
#
#   bash scripts/bench-python.sh
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/py-bench
[ -x "$venv/bin/python" ] || python3 -m venv "$venv"
"$venv/bin/pip" install -q --upgrade pip
"$venv/bin/pip" install -q "gymnasium>=1.0" numpy
"$venv/bin/pip" install -q --force-reinstall --no-deps ./python
cargo build --release --locked --bin slewsway
"$venv/bin/python" python/benches/bench.py target/release/slewsway
