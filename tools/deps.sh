#!/bin/sh
# deps.sh - install the Debian packages ptlf builds and tests with.
# Quick when everything is there; as root it installs what is missing,
# otherwise it names the packages and fails. `deps.sh slurm`: the one-node
# Slurm cluster of `make test-slurm` (slurmctld, slurmd, munge) instead.
set -eu
PKGS="gcc make libzstd-dev zstd libcmocka-dev liblapacke-dev libpng-dev libjpeg-dev libgif-dev clang libclang-rt-14-dev python3 python3-numpy python3-pil valgrind pkg-config libdraco-dev libeigen3-dev libcjson-dev libosmesa6-dev gcc-arm-none-eabi libnewlib-arm-none-eabi gcc-aarch64-linux-gnu gcc-arm-linux-gnueabihf libc6-dev-armhf-cross gcc-powerpc-linux-gnu libc6-dev-powerpc-cross qemu-user lld chromium nodejs npm parallel"
[ "${1:-}" = slurm ] && PKGS="slurmctld slurmd slurm-client munge parallel"
missing=""
for p in $PKGS; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
# python3 may come from elsewhere than Debian (pyenv): accept it if it runs.
case " $missing " in *" python3 "*) command -v python3 >/dev/null 2>&1 && missing=$(echo "$missing" | sed 's/ python3//') ;; esac
# node and npm likewise (nodesource's nodejs package carries npm itself).
for cmd in nodejs:node npm:npm; do
    case " $missing " in *" ${cmd%%:*} "*) command -v "${cmd#*:}" >/dev/null 2>&1 && missing=$(echo "$missing" | sed "s/ ${cmd%%:*}\b//") ;; esac
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" -ne 0 ]; then
    echo "ptlf needs these Debian packages: $missing" >&2
    echo "install them with: sudo apt-get install -y$missing" >&2
    exit 1
fi
echo "installing:$missing" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq >/dev/null
apt-get install -y -qq $missing >/dev/null
