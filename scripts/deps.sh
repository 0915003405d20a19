#!/bin/sh
# Installs the Debian packages portnet needs, only those that are missing.
# Called by `make deps` (and so by `make demo`) and by .ci/run; needs root for apt-get.
set -e
packages="make gcc g++ clang flex bison liblapacke-dev libopenblas0-serial libcmocka-dev libslicot-dev gnuplot-nox pkg-config valgrind time libsuitesparse-dev openmpi-bin libopenmpi-dev libarpack2-dev unzip libxml2-utils cppcheck"
missing=""
for p in $packages; do
  dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"
done
if [ -n "$missing" ]; then
  echo "deps: installing$missing"
  if [ "$(id -u)" != 0 ]; then SUDO=sudo; else SUDO=; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq $missing >/dev/null
fi
