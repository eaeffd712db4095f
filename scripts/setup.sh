#!/usr/bin/env bash
# Installs what the build and the tests need, idempotently: Debian packages
# (only when missing), a Python virtual environment in .venv with the pinned
# requirements of the profile. Safe to run again.
#
#   scripts/setup.sh run    the build and the command line: the ONNX Runtime
#                           library the `gaitnet` command loads (requirements-run.txt)
#   scripts/setup.sh [test] also the Python tests and training: PyTorch, Pinocchio,
#                           SciPy, Ray, ... (requirements-test.txt, which includes the run set)
set -euo pipefail
cd "$(dirname "$0")/.."
profile=${1:-test}
case "$profile" in
    run) requirements=requirements-run.txt ;;
    test) requirements=requirements-test.txt ;;
    *) echo "usage: scripts/setup.sh [run|test] (got '$profile')" >&2; exit 2 ;;
esac

# Rust from rustup (Debian's packaged rustc is too old), where no cargo is found.
[ -x "$HOME/.cargo/bin/cargo" ] && export PATH="$HOME/.cargo/bin:$PATH"
need_apt=()
command -v cc >/dev/null || need_apt+=(build-essential)
command -v cargo >/dev/null || command -v curl >/dev/null || need_apt+=(curl ca-certificates)
python3 -c "import venv, ensurepip" 2>/dev/null || need_apt+=(python3-venv)
# The report figures' font (gait_analysis::plots).
[ -f /usr/share/fonts/truetype/dejavu/DejaVuSans.ttf ] || need_apt+=(fonts-dejavu-core)
# Software Vulkan (lavapipe) for the viewer's offscreen rendering and its tests.
ldconfig -p | grep 'libvulkan\.so\.1' >/dev/null || need_apt+=(libvulkan1)
ls /usr/share/vulkan/icd.d/lvp_icd.*.json >/dev/null 2>&1 || need_apt+=(mesa-vulkan-drivers)
if [ ${#need_apt[@]} -gt 0 ]; then
    echo "setup: installing ${need_apt[*]}"
    if [ "$(id -u)" -eq 0 ]; then SUDO=""; else SUDO="sudo"; fi
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q "${need_apt[@]}"
fi
if ! command -v cargo >/dev/null; then
    echo "setup: installing Rust (rustup: stable, with rustfmt and clippy) into ~/.cargo"
    # rustup-init knows what to do by its file name.
    init_dir=$(mktemp -d)
    curl --proto '=https' --tlsv1.2 -sSf -o "$init_dir/rustup-init" \
        "https://static.rust-lang.org/rustup/dist/$(uname -m)-unknown-linux-gnu/rustup-init"
    chmod +x "$init_dir/rustup-init"
    "$init_dir/rustup-init" -y -q --profile minimal --default-toolchain stable --component rustfmt,clippy
    rm -rf "$init_dir"
    export PATH="$HOME/.cargo/bin:$PATH"
fi
# The format and lint gates' components, where rustup manages the toolchain.
if command -v rustup >/dev/null; then
    cargo fmt --version >/dev/null 2>&1 || rustup component add rustfmt
    cargo clippy --version >/dev/null 2>&1 || rustup component add clippy
fi
# The workspace's minimum Rust (Cargo.toml's rust-version) against the installed rustc.
need_rust=$(sed -n 's/^rust-version *= *"\([0-9.]*\)".*/\1/p' Cargo.toml)
have_rust=$(rustc --version | awk '{print $2}')
if [ "$(printf '%s\n%s\n' "$need_rust" "$have_rust" | sort -V | head -n1)" != "$need_rust" ]; then
    if command -v rustup >/dev/null; then
        echo "setup: rustc $have_rust is older than the $need_rust this workspace needs (Cargo.toml rust-version): rustup update stable"
        rustup update stable
        rustup default stable
    else
        echo "setup: rustc $have_rust is older than the $need_rust this workspace needs (Cargo.toml rust-version), and no rustup manages it: install Rust from https://rustup.rs" >&2
        exit 1
    fi
fi

if [ ! -x .venv/bin/python ]; then
    python3 -m venv .venv
fi
# One stamp per profile, holding the requirement files it was installed from.
stamp=.venv/.requirements-$profile
if [ ! -f "$stamp" ] || ! cat requirements-run.txt "$requirements" | cmp -s - "$stamp"; then
    .venv/bin/pip install -q --upgrade pip
    .venv/bin/pip install -q -r "$requirements"
    if [ "$profile" = test ]; then
        # The trainer package (python_train/pyproject.toml), editable; its dependencies came with the requirements.
        .venv/bin/pip install -q --no-deps --no-build-isolation -e ./python_train
    fi
    cat requirements-run.txt "$requirements" > "$stamp"
fi
