#!/usr/bin/env bash
# Builds the Python package into a fresh virtual environment with pip (maturin as the PEP 517 backend) and
# runs its tests (pytest: parity with the command line, errors, threads, Ctrl-C, memory, the examples and the
# notebook). Here the package is built in Cargo's dev profile, sharing the `cargo test` build's compiled
# library and dependencies (Cargo.toml turns on the same features for both, so neither this build nor the
# `cargo build` below compiles them again); `pip install ./python` for use builds the optimised `python` profile.
set -euo pipefail
cd "$(dirname "$0")/.."
venv=target/python-venv
rm -rf "$venv"
python3 -m venv "$venv"
"$venv/bin/pip" install -q --upgrade pip
MATURIN_PEP517_ARGS="--profile dev" "$venv/bin/pip" install -q "./python[test]"
# The command line the parity tests compare with.
cargo build -q
MECANUM_MRAC_BIN="$PWD/target/debug/mecanum-mrac" "$venv/bin/python" -m pytest -q -p no:cacheprovider python/tests "$@"
