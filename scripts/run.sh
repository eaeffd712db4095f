#!/usr/bin/env bash
# Sets up, builds (release) and runs the main job: the dynamics benchmark.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh run
cargo build --release --workspace
./target/release/gaitnet bench "$@"
