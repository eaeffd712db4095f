#!/usr/bin/env bash
# Sets up and runs every test: Rust unit and integration tests (release
# profile), then the Python module and its tests (Pinocchio cross-check).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
cargo build --release --workspace
cargo test --release --workspace
.venv/bin/maturin develop --release -q -m crates/trainer_bridge/Cargo.toml
.venv/bin/pytest tests/python -q -rs
