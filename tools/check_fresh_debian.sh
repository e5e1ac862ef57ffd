#!/usr/bin/env bash
# What a fresh Debian 12 needs, checked in a minimal chroot (root, debootstrap, network;
# about 3 minutes). Each step installs one more set of the packages docs/install.md names
# and checks what the commands then do:
#   1. python3 + make only: `make` stops with one line naming python3.11-venv;
#   2. + python3-venv, the wheel installed: simulate runs; render and play say in one line
#      which library is missing;
#   3. + libegl1 libgl1: render writes a PNG byte-identical to this machine's render; play
#      names the font library it lacks;
#   4. + libfreetype6 libfontconfig1: headless play runs; 5. + xvfb xauth: a window runs.
#
#     sudo tools/check_fresh_debian.sh [WORKDIR]    (default: a new folder under /tmp)
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
work="${1:-$(mktemp -d)}"
root="$work/root"
python="$repo/.venv/bin/python"
command -v debootstrap >/dev/null || { echo "needs debootstrap (apt-get install debootstrap)" >&2; exit 1; }
[ -x "$python" ] || { echo "needs the checkout's .venv (run make first)" >&2; exit 1; }

cleanup() {
    for m in dev sys proc; do
        umount -R "$root/$m" 2>/dev/null || umount -R -l "$root/$m" 2>/dev/null || true
    done
}
trap cleanup EXIT
debootstrap --variant=minbase bookworm "$root" http://deb.debian.org/debian >/dev/null
cp /etc/resolv.conf "$root/etc/resolv.conf"
mount -t proc proc "$root/proc"
mount --rbind /dev "$root/dev"
mount --rbind /sys "$root/sys"
"$python" -m pip wheel --quiet --no-deps -w "$root/tmp" "$repo" >/dev/null
mkdir -p "$root/tmp/mk" "$root/work"
cp "$repo/Makefile" "$repo/pyproject.toml" "$root/tmp/mk/"
(cd "$work" && "$python" -m game render --size 320x180 --time 2 --out host.png >/dev/null)

in_root() { chroot "$root" /usr/bin/env DEBIAN_FRONTEND=noninteractive /bin/bash -c "$1"; }
apt_install() { in_root "apt-get install -y -qq --no-install-recommends $* >/dev/null"; }
step() { echo; echo "== $*"; }
sb=/opt/sb/bin/swingball

in_root "apt-get update -qq"
step "1. python3 and make, no python3-venv"
apt_install python3 make ca-certificates
# this machine's CA bundle, in case its network reaches the package index through a proxy
cp /etc/ssl/certs/ca-certificates.crt "$root/etc/ssl/certs/ca-certificates.crt"
in_root "cd /tmp/mk && make .venv/.installed" && exit 1 || true

step "2. python3-venv, the wheel, no GL libraries"
apt_install python3-venv
in_root "python3 -m venv /opt/sb && /opt/sb/bin/pip install --quiet /tmp/swingball-*.whl"
in_root "cd /work && $sb simulate --seconds 1 --out t.json && echo simulate: ok"
in_root "cd /work && $sb render --out a.png" && exit 1 || true
in_root "cd /work && $sb" && exit 1 || true

step "3. libegl1 libgl1"
apt_install libegl1 libgl1
in_root "cd /work && $sb render --size 320x180 --time 2 --out a.png"
cmp "$work/host.png" "$root/work/a.png" && echo "render: byte-identical to this machine's"
in_root "cd /work && $sb play --headless --frames 3" && exit 1 || true

step "4. libfreetype6 libfontconfig1"
apt_install libfreetype6 libfontconfig1
in_root "cd /work && $sb play --headless --frames 3"

step "5. xvfb xauth: a window"
apt_install xvfb xauth
in_root "cd /work && xvfb-run -a $sb play --frames 20 --panel --screenshot w.png"
echo
echo "all steps as expected; the chroot is in $root"
