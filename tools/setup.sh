#!/usr/bin/env bash
# One-command set-up on Debian bookworm (as root):
#   bash tools/setup.sh        install, build, run the default job (compression test)
#   bash tools/setup.sh test   install, build, run every test (ctest)
set -euo pipefail
cd "$(dirname "$0")/.."
ROOT="$PWD"
BUILD="${MORTAR_BUILD_DIR:-$ROOT/build}"
JOBS="${MORTAR_JOBS:-2}"
what="${1:-run}"

bash "$ROOT/tools/install-deps.sh"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j "$JOBS"

export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
case "$what" in
  run)
    mkdir -p "$ROOT/out/compression"
    cd "$ROOT/out/compression"
    mpirun --oversubscribe -np "$JOBS" "$BUILD/lmp-mortar" -in "$ROOT/inputs/compression/in.compression"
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
