#!/usr/bin/env bash
# A Debian 13 (trixie) chroot for building and testing the extension against
# LAMMPS 4Feb2025, made with debootstrap (run as root on any Debian host):
#
#   bash tools/make-trixie-chroot.sh                 make the chroot (reused if it is there)
#   bash tools/make-trixie-chroot.sh test            copy the checkout in, run `bash tools/setup.sh test`
#   bash tools/make-trixie-chroot.sh run             ... `bash tools/setup.sh` (the default job)
#   bash tools/make-trixie-chroot.sh exec CMD ...    copy the checkout in, run CMD in it (in the chroot)
#   bash tools/make-trixie-chroot.sh shell           a shell in the chroot's copy of the checkout
#   bash tools/make-trixie-chroot.sh remove          delete the chroot
#
# MORTAR_TRIXIE_ROOT   where the chroot lives (default /var/lib/mortar/trixie)
# MORTAR_MIRROR        Debian mirror (default http://deb.debian.org/debian)
#
# The chroot is a plain debootstrap minbase of trixie; the checkout is copied
# (build/ and out/ left out) to /root/mortar inside it, so the chroot's build
# never mixes with the host's.  /proc, /sys, /dev, /dev/pts and /dev/shm are
# mounted for the time of a command (Open MPI needs them) and unmounted on
# exit, whatever the exit.  A chroot that was not completed (no marker
# .mortar-chroot-ok) is removed and made again.
set -euo pipefail

ROOT_DIR="$(cd "$(dirname "$0")/.." && pwd)"
CHROOT="${MORTAR_TRIXIE_ROOT:-/var/lib/mortar/trixie}"
MIRROR="${MORTAR_MIRROR:-http://deb.debian.org/debian}"
SUITE=trixie
MARKER="$CHROOT/.mortar-chroot-ok"
what="${1:-make}"

die() { echo "make-trixie-chroot: $*" >&2; exit 1; }
[ "$(id -u)" = 0 ] || die "run as root (debootstrap and chroot need it)"

mounted=()
cleanup() {
  local i
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do
    umount -l "${mounted[i]}" 2>/dev/null || true
  done
  mounted=()
}
trap cleanup EXIT INT TERM

mount_one() {   # mount_one TARGET ARGS...
  local target="$1"; shift
  mkdir -p "$target"
  if ! mountpoint -q "$target"; then
    mount "$@" "$target"
    mounted+=("$target")
  fi
}

mount_all() {
  mount_one "$CHROOT/proc" -t proc proc
  mount_one "$CHROOT/sys" -t sysfs sysfs
  mount_one "$CHROOT/dev" --bind /dev
  mount_one "$CHROOT/dev/pts" -t devpts devpts
  mount_one "$CHROOT/dev/shm" -t tmpfs -o mode=1777 shm
  cp -L /etc/resolv.conf "$CHROOT/etc/resolv.conf" 2>/dev/null || true
}

make_chroot() {
  if [ -f "$MARKER" ] && grep -qs "VERSION_CODENAME=$SUITE" "$CHROOT/etc/os-release"; then
    echo "make-trixie-chroot: reusing $CHROOT ($(. "$CHROOT/etc/os-release"; echo "$PRETTY_NAME"))"
    return
  fi
  if [ -e "$CHROOT" ]; then
    echo "make-trixie-chroot: $CHROOT is incomplete; removing it and starting again"
    remove_chroot
  fi
  command -v debootstrap >/dev/null || {
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -q && apt-get install -y -q --no-install-recommends debootstrap
  }
  [ -f /usr/share/debootstrap/scripts/$SUITE ] || die "this debootstrap does not know '$SUITE'; upgrade debootstrap"
  mkdir -p "$(dirname "$CHROOT")"
  local t0=$SECONDS
  debootstrap --variant=minbase --include=ca-certificates "$SUITE" "$CHROOT" "$MIRROR"
  cat > "$CHROOT/etc/apt/sources.list" <<EOF
deb $MIRROR $SUITE main
deb $MIRROR $SUITE-updates main
EOF
  # no recommends, no translations: as the host's apt set-up
  cat > "$CHROOT/etc/apt/apt.conf.d/90mortar" <<'EOF'
APT::Install-Recommends "false";
Acquire::Languages "none";
EOF
  touch "$MARKER"
  echo "make-trixie-chroot: made $CHROOT in $((SECONDS - t0)) s"
}

remove_chroot() {
  local m
  # never delete through a live mount (e.g. /dev bound from the host)
  for m in dev/shm dev/pts dev sys proc; do
    if mountpoint -q "$CHROOT/$m"; then umount -l "$CHROOT/$m" || die "cannot unmount $CHROOT/$m"; fi
  done
  if grep -qs " $CHROOT/" /proc/mounts; then die "something is still mounted under $CHROOT"; fi
  rm -rf --one-file-system "$CHROOT"
}

copy_checkout() {
  # the working tree as it is (uncommitted edits included), without build outputs
  local dest="$CHROOT/root/mortar"
  mkdir -p "$dest"
  find "$dest" -mindepth 1 -maxdepth 1 ! -name build ! -name out -exec rm -rf {} +
  (cd "$ROOT_DIR" && tar -c --exclude=./build --exclude='./build-*' --exclude=./out --exclude=.git \
       --exclude='__pycache__' --exclude='*.egg-info' .) | tar -x -C "$dest"
}

in_chroot() {   # in_chroot CMD...: run CMD in the chroot's copy of the checkout
  mount_all
  chroot "$CHROOT" /usr/bin/env -i HOME=/root TERM="${TERM:-dumb}" LANG=C.UTF-8 \
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin \
    ${MORTAR_JOBS:+MORTAR_JOBS=$MORTAR_JOBS} \
    /bin/bash -c 'cd /root/mortar && exec "$@"' bash "$@"
}

case "$what" in
  make) make_chroot ;;
  test|run)
    make_chroot; copy_checkout
    t0=$SECONDS
    rc=0
    in_chroot nice -n "${MORTAR_NICE:-5}" bash tools/setup.sh "$what" || rc=$?
    echo "make-trixie-chroot: 'bash tools/setup.sh $what' in $CHROOT: exit $rc after $((SECONDS - t0)) s"
    exit $rc
    ;;
  exec)
    shift; [ $# -gt 0 ] || die "exec needs a command"
    make_chroot; copy_checkout; in_chroot "$@" ;;
  shell) make_chroot; copy_checkout; in_chroot /bin/bash -i ;;
  remove) remove_chroot ;;
  *) die "unknown command '$what' (make, test, run, exec CMD..., shell, remove)" ;;
esac
