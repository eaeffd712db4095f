#!/usr/bin/env bash
# Installs the `gaitnet` command under PREFIX (default ~/.local) so that it
# runs from any directory, without this checkout:
#
#   PREFIX/bin/gaitnet                         the command (model, norms and meshes embedded)
#   PREFIX/share/gaitnet/policies/...          the shipped policies (ONNX networks, manifests)
#   PREFIX/share/gaitnet/lib/libonnxruntime.so.<version>   the ONNX Runtime library
#
# The binary finds its data directory as PREFIX/share/gaitnet beside its own
# folder (or $GAITNET_DATA; crates/csn_runtime/src/data.rs). Usage:
#   scripts/install.sh [PREFIX]
set -euo pipefail
cd "$(dirname "$0")/.."
prefix=$(realpath -m "${1:-$HOME/.local}")
scripts/setup.sh run
# The workspace's target folder, so that an earlier release build is reused.
CARGO_TARGET_DIR=${CARGO_TARGET_DIR:-$PWD/target} cargo install --locked --path crates/cli --root "$prefix"
data="$prefix/share/gaitnet"
mkdir -p "$data/lib"
rm -rf "$data/policies"
cp -r assets/policies "$data/policies"
lib=$(ls .venv/lib/python3*/site-packages/onnxruntime/capi/libonnxruntime.so.* | sort | tail -n 1)
cp "$lib" "$data/lib/"
echo "installed $prefix/bin/gaitnet; data in $data"
