#!/usr/bin/env bash
# One-command set-up on Debian 12 (bookworm) or 13 (trixie), as root:
#   bash tools/setup.sh        install, build, install the programs, run the default job (compression
#                              test of the calibrated concrete: prints E, nu, fc, the peak strain; figure)
#   bash tools/setup.sh test   install, build, install the programs, run every test (ctest)
# MORTAR_BUILD_DIR (build/), MORTAR_JOBS (2), MORTAR_PREFIX (/usr/local),
# MORTAR_INSTALL=0 (do not install the programs and the Python tools).
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
BUILD="${MORTAR_BUILD_DIR:-$ROOT/build}"
JOBS="${MORTAR_JOBS:-2}"
PREFIX="${MORTAR_PREFIX:-/usr/local}"
what="${1:-run}"

bash "$ROOT/tools/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DCMAKE_INSTALL_PREFIX="$PREFIX"
cmake --build "$BUILD" -j "$JOBS"

# Install: lmp-mortar, liggghts-mortar in $PREFIX/bin, libmortar.so in
# $PREFIX/lib; the Python tools (pyproject.toml) as an editable install into
# Debian's python3, so that mortar-analysis, mortar-scenes, mortar-calibrate
# are on PATH and `python3 -m mortar_analysis` works anywhere.
# MORTAR_INSTALL=0 skips both.
if [ "${MORTAR_INSTALL:-1}" != 0 ]; then
  cmake --install "$BUILD"
  ldconfig
  PIP_FIND_LINKS= /usr/bin/python3 -m pip install -q --no-index --no-build-isolation \
      --break-system-packages -e "$ROOT"
  echo "setup: installed lmp-mortar, liggghts-mortar ($PREFIX/bin), libmortar.so ($PREFIX/lib), mortar-analysis, mortar-scenes, mortar-calibrate"
fi

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
case "$what" in
  run)
    # the calibrated concrete: random packing, bonds to near neighbours
    # (interaction range 1.5), softening and crushing bonds
    # (inputs/materials/calibrated.r15.in), loaded to 1.5 x its peak strain
    # with the time-to-solution option (tts 1: 0.2 /s, 0.05 /s from the first
    # break, docs/speed_vs_error.md); atom snapshots every 5e-5 of strain
    # for the elastic fit
    mkdir -p "$ROOT/out/compression"
    cd "$ROOT/out/compression"
    mpirun --oversubscribe -np "$JOBS" "$BUILD/lmp-mortar" -in "$ROOT/inputs/compression/in.compression" \
        -var packing random -var range 1.5 -var sdir "$ROOT/inputs/compression" -var tts 1 -var estage 5e-5
    # E, nu, fc, the strain at the peak and the stress-strain figure
    PYTHONPATH="$ROOT/tools" /usr/bin/python3 -m mortar_analysis material "$ROOT/out/compression" \
        --json "$ROOT/out/compression/material.json"
    echo "setup: outputs of the compression test are in $ROOT/out/compression"
    ;;
  test)
    ctest --test-dir "$BUILD" -j "$JOBS" --output-on-failure
    ;;
  *)
    echo "usage: bash tools/setup.sh [run|test]" >&2
    exit 2
    ;;
esac
