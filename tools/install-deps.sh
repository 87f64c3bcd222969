#!/usr/bin/env bash
# Installs everything the extension needs on Debian bookworm (run as root):
# Debian's LAMMPS + Open MPI, the build tools, GoogleTest, the Python stack,
# and the Debian source package of the same LAMMPS version, whose src/ has
# the full headers (liblammps-dev lacks fmt/ that utils.h needs).
set -euo pipefail

LAMMPS_SRC_ROOT="${MORTAR_LAMMPS_SRC_ROOT:-/opt/mortar-deps}"
PACKAGES=(
  lammps liblammps-dev openmpi-bin libopenmpi-dev
  cmake g++ make pkg-config libgtest-dev googletest
  python3 python3-lammps python3-numpy python3-matplotlib python3-mdanalysis
  python3-pytest python3-tqdm python3-networkx ffmpeg dpkg-dev
  liggghts libliggghts-dev
)

need_install=0
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need_install=1
done

if [ "$need_install" = 1 ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -q
  apt-get install -y -q --no-install-recommends "${PACKAGES[@]}"
fi

# deb-src entry for bookworm main, so that `apt-get source lammps` works.
if ! grep -rqs "^Types:.*deb-src" /etc/apt/sources.list.d/ && ! grep -qs "^deb-src" /etc/apt/sources.list; then
  cat > /etc/apt/sources.list.d/mortar-deb-src.sources <<'SRC'
Types: deb-src
URIs: http://deb.debian.org/debian
Suites: bookworm bookworm-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg
SRC
  apt-get update -q
fi

version="$(dpkg-query -W -f='${source:Upstream-Version}' liblammps-dev)"
marker="$LAMMPS_SRC_ROOT/lammps-$version/src/fmt/format.h"
if [ ! -f "$marker" ]; then
  mkdir -p "$LAMMPS_SRC_ROOT"
  (cd "$LAMMPS_SRC_ROOT" && apt-get source -q --download-only lammps && \
     dpkg-source --no-check -x lammps_*.dsc "lammps-$version" && rm -f lammps_*)
fi
[ -f "$marker" ] || { echo "install-deps: LAMMPS headers not found at $marker" >&2; exit 1; }
ln -sfn "$LAMMPS_SRC_ROOT/lammps-$version" "$LAMMPS_SRC_ROOT/lammps"
echo "install-deps: LAMMPS $version headers in $LAMMPS_SRC_ROOT/lammps/src"
