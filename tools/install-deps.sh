#!/usr/bin/env bash
# Installs everything the extension needs on Debian 12 (bookworm) or 13
# (trixie), as root: Debian's LAMMPS + Open MPI, the build tools, GoogleTest,
# the Python stack, and the Debian source package of the installed LAMMPS
# version, whose src/ has the full headers (liblammps-dev lacks fmt/ that
# utils.h needs).  The release comes from /etc/os-release; the deb-src entry
# written is for that release.  Stops when the fetched headers are not the
# installed library's LAMMPS version.
set -euo pipefail

die() { echo "install-deps: $*" >&2; exit 1; }

LAMMPS_SRC_ROOT="${MORTAR_LAMMPS_SRC_ROOT:-/opt/mortar-deps}"
MIRROR="${MORTAR_MIRROR:-http://deb.debian.org/debian}"

[ -r /etc/os-release ] || die "/etc/os-release not found: cannot tell the Debian release"
# shellcheck disable=SC1091
. /etc/os-release
[ "${ID:-}" = debian ] || die "this script supports Debian 12 (bookworm) and 13 (trixie); /etc/os-release says ID=${ID:-?}"
SUITE="${VERSION_CODENAME:-}"
case "$SUITE" in
  bookworm|trixie) ;;
  "") die "/etc/os-release has no VERSION_CODENAME (Debian testing/sid?): supported are bookworm and trixie" ;;
  *) echo "install-deps: warning: Debian '$SUITE' is not tested (tested: bookworm, trixie); going on" >&2 ;;
esac

PACKAGES=(
  lammps liblammps-dev openmpi-bin libopenmpi-dev
  cmake g++ make pkg-config libgtest-dev googletest
  python3 python3-lammps python3-numpy python3-matplotlib python3-mdanalysis
  python3-pytest python3-tqdm python3-networkx python3-yaml ffmpeg dpkg-dev
  python3-pip python3-setuptools python3-venv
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

# The installed library: the source package version of liblammps-dev
# (apt-get source fetches exactly that) and the LAMMPS version string
# compiled into liblammps.so.
src_version="$(dpkg-query -W -f='${source:Version}' liblammps-dev)"
upstream="$(dpkg-query -W -f='${source:Upstream-Version}' liblammps-dev)"
libfile="$(readlink -f "$(dpkg-query -L liblammps-dev | grep -E '/liblammps\.so$' | head -1)")"
[ -f "$libfile" ] || die "liblammps.so not found (is liblammps-dev installed?)"
lib_lammps_version="$(grep -aoE '(^|[^0-9A-Za-z ])[0-9]{1,2} (Jan|Feb|Mar|Apr|May|Jun|Jul|Aug|Sep|Oct|Nov|Dec) 20[0-9]{2}[^0-9A-Za-z ]' "$libfile" |
                      sed -E 's/^[^0-9]//; s/[^0-9]$//' | sort | uniq -c | sort -rn | awk 'NR==1{print $2" "$3" "$4}')"
[ -n "$lib_lammps_version" ] || die "no LAMMPS version string found in $libfile"

# deb-src entry for this release's main, so that `apt-get source lammps`
# finds the installed version; written only when no configured deb-src
# entry has it.  Our own entry is rewritten when it names another release
# (e.g. one written on bookworm before an upgrade).
SRC_LIST=/etc/apt/sources.list.d/mortar-deb-src.sources
want_src="Types: deb-src
URIs: $MIRROR
Suites: $SUITE $SUITE-updates
Components: main
Signed-By: /usr/share/keyrings/debian-archive-keyring.gpg"
have_source() { apt-get source -qq --print-uris "lammps=$src_version" >/dev/null 2>&1; }
ensure_deb_src() {
  if [ -f "$SRC_LIST" ] && [ "$(cat "$SRC_LIST")" != "$want_src" ]; then
    printf '%s\n' "$want_src" > "$SRC_LIST"
    apt-get update -q
  fi
  if ! have_source; then
    printf '%s\n' "$want_src" > "$SRC_LIST"
    apt-get update -q
    have_source || die "no deb-src entry has lammps $src_version (wrote $SRC_LIST for $SUITE); the mirror $MIRROR may no longer carry it"
  fi
}

tree="$LAMMPS_SRC_ROOT/lammps-$upstream"
marker="$tree/src/fmt/format.h"
hdr_version() { sed -nE 's/^#define LAMMPS_VERSION "(.*)"/\1/p' "$tree/src/version.h" 2>/dev/null; }
if [ -f "$marker" ] && [ "$(hdr_version)" != "$lib_lammps_version" ]; then
  # e.g. the 29Sep2021 source unpacked under this name by an older script
  echo "install-deps: $tree holds LAMMPS '$(hdr_version)', the library is '$lib_lammps_version': fetching again"
  rm -rf "$tree"
fi
if [ ! -f "$marker" ]; then
  ensure_deb_src
  mkdir -p "$LAMMPS_SRC_ROOT"
  rm -rf "$tree"
  work="$(mktemp -d "$LAMMPS_SRC_ROOT/fetch.XXXXXX")"
  chmod 755 "$work"    # apt's _apt user downloads into it
  (cd "$work" && apt-get source -q --download-only "lammps=$src_version") || true
  dsc="$(ls "$work"/lammps_*.dsc 2>/dev/null | head -1 || true)"
  orig="$(ls "$work"/lammps_*.orig.tar.* 2>/dev/null | head -1 || true)"
  if [ -n "$dsc" ]; then
    dpkg-source --no-check -x "$dsc" "$tree" >/dev/null
  elif [ -n "$orig" ]; then
    # a mirror without the .dsc: the upstream tarball's src/ is all the
    # build needs (Debian's patches of this version change no header)
    echo "install-deps: no .dsc for lammps $src_version on the mirror; unpacking src/ of $(basename "$orig")"
    mkdir -p "$tree"
    tar -xf "$orig" -C "$tree" --strip-components=1 --wildcards '*/src/*'
  else
    rm -rf "$work"
    die "apt-get source lammps=$src_version fetched nothing (see above)"
  fi
  rm -rf "$work"
fi
[ -f "$marker" ] || die "LAMMPS headers not found at $marker"

hdr_lammps_version="$(hdr_version)"
if [ "$hdr_lammps_version" != "$lib_lammps_version" ]; then
  die "the LAMMPS headers in $tree/src are version '$hdr_lammps_version' but the installed library $libfile is '$lib_lammps_version'; remove $tree and run again (or set MORTAR_LAMMPS_SRC_ROOT)"
fi
ln -sfn "$tree" "$LAMMPS_SRC_ROOT/lammps"
echo "install-deps: Debian $SUITE, LAMMPS $lib_lammps_version (package $src_version): headers in $LAMMPS_SRC_ROOT/lammps/src"
