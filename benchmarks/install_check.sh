#!/usr/bin/env bash
# Install this checkout anywhere (issue 23): a non-editable `pip install` into a fresh virtual
# environment (no system site-packages, so every dependency is installed as a user would), then
# `foldenv plan --no-render` and `foldenv validate` from an empty folder outside the checkout.
#
#   benchmarks/install_check.sh [WORKDIR]     # default: a new folder under ${TMPDIR:-/tmp}
#
# torch first at the pinned version, as `make setup` does (a plain `pip install torch` can pull a
# multi-GB CUDA build). Prints each phase's time; exits non-zero at the first failure.
set -euo pipefail
CHECKOUT="$(cd "$(dirname "$0")/.." && pwd)"
WORK="${1:-$(mktemp -d "${TMPDIR:-/tmp}/foldenv-install.XXXXXX")}"
PYTHON="${PYTHON:-python3}"
mkdir -p "$WORK"
TORCH="$(grep -E '^torch==' "$CHECKOUT/constraints.txt" || echo 'torch==2.13.0')"
t0=$SECONDS
phase() { echo "[$((SECONDS - t0)) s] $*"; }

phase "fresh venv in $WORK/venv ($("$PYTHON" --version))"
"$PYTHON" -m venv "$WORK/venv"
BIN="$WORK/venv/bin"
"$BIN/python" -m pip install --quiet --no-warn-script-location --upgrade pip
phase "pip install $TORCH"
"$BIN/python" -m pip install --quiet --no-warn-script-location -c "$CHECKOUT/constraints.txt" "$TORCH"
# From a copy of the checkout's files: pip builds in the source folder (build/), and a stale
# build/ there could slip old files into the install.
phase "pip install $CHECKOUT (a copy in $WORK/src; not editable)"
rm -rf "$WORK/src" && mkdir -p "$WORK/src"
tar -C "$CHECKOUT" --exclude=./.venv --exclude=./build --exclude=./runs --exclude='*.egg-info' --exclude=__pycache__ \
    --exclude=.git -cf - . | tar -C "$WORK/src" -xf -
"$BIN/python" -m pip install --quiet --no-warn-script-location -c "$CHECKOUT/constraints.txt" "$WORK/src"
EMPTY="$WORK/empty"
rm -rf "$EMPTY" && mkdir -p "$EMPTY" && cd "$EMPTY"  # outside the checkout: `import foldenv` finds the install only
LOC="$("$BIN/python" -c 'import foldenv, pathlib; print(pathlib.Path(foldenv.__file__).parent)')"
case "$LOC" in "$CHECKOUT"*) echo "foldenv imports from the checkout ($LOC), not the install" >&2; exit 1;; esac
phase "installed at $LOC"

phase "foldenv plan --no-render (in $EMPTY)"
"$BIN/foldenv" plan --no-render | tail -n 2
phase "foldenv validate runs/plan/plan.json"
"$BIN/foldenv" validate runs/plan/plan.json
phase "done: installed, planned and validated from an empty folder"
