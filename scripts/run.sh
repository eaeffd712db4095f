#!/usr/bin/env bash
# Sets up, builds (release) and runs the main job: the dynamics benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh run
# A Rust toolchain that setup.sh installed with rustup lives in ~/.cargo/bin.
command -v cargo >/dev/null || export PATH="$HOME/.cargo/bin:$PATH"
cargo build --release --workspace
./target/release/gaitnet bench "$@"
