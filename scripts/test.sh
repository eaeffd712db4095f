#!/usr/bin/env bash
# Sets up and runs every test: the format and lint gates, Rust unit and
# integration tests (release profile), then the Python module and its tests
# (Pinocchio and OpenSim cross-checks; the OpenSim one exports with the
# release `gaitnet` command built here).
#
# Tests that need the original's model files (the shared reference folder
# beside the checkout, ../shared/anchors/gaitnet) are #[ignore]d: a clone
# without it lists them as ignored in each test binary's summary, and this
# script runs them (and only them) when the folder is present.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# A Rust toolchain that setup.sh installed with rustup lives in ~/.cargo/bin.
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"
cargo fmt --all --check
cargo clippy --release --workspace --all-targets -- -D warnings
cargo build --release --workspace
cargo test --release --workspace
if [ -d ../shared/anchors/gaitnet ]; then
    echo "test.sh: ../shared/anchors/gaitnet is present: running the tests that need it"
    cargo test --release --workspace -- --ignored
else
    echo "test.sh: ../shared/anchors/gaitnet is absent: the tests that need it stay ignored (see the 'ignored' counts above)"
fi
.venv/bin/maturin develop --release -q -m crates/trainer_bridge/Cargo.toml
.venv/bin/pytest tests/python -q -rs
