#!/usr/bin/env bash
# The uninstalled pkg-config file of a build tree (README, "Installing and
# linking"): PKG_CONFIG_PATH=BUILD/meson-uninstalled finds
# dieselsim-uninstalled.pc for `pkg-config dieselsim`; its -I and -L point to
# directories that exist, with the headers and the library in them, and an
# outside program compiled and linked with its flags runs.
# Usage: check-uninstalled-pc.sh BUILD_ROOT CC
set -euo pipefail
build=$1 cc=$2 # cc may be several words (ccache cc)
command -v pkg-config >/dev/null || { echo "SKIP: pkg-config not found"; exit 77; }
fail() { echo "FAIL: $*"; exit 1; }
src=$(cd "$(dirname "$0")" && pwd)
export PKG_CONFIG_PATH=$build/meson-uninstalled
pc=$build/meson-uninstalled/dieselsim-uninstalled.pc
[ -f "$pc" ] || fail "$pc not generated"
pkg-config --validate dieselsim || fail "the uninstalled dieselsim.pc does not validate"
cflags=$(pkg-config --cflags dieselsim)
libs=$(pkg-config --static --libs dieselsim)
for f in $cflags; do
    case $f in -I*) [ -f "${f#-I}/dieselsim/dieselsim.h" ] || fail "$f: no dieselsim/dieselsim.h there" ;; esac
done
libdir=
for f in $libs; do
    case $f in -L*) libdir=${f#-L} ;; esac
done
[ -n "$libdir" ] || fail "no -L in '$libs'"
ls "$libdir"/libdieselsim.* >/dev/null 2>&1 || fail "-L$libdir has no libdieselsim"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# shellcheck disable=SC2086
$cc -std=c99 -Wall -Werror "$src/consumer.c" $cflags $libs -o "$tmp/consumer"
LD_LIBRARY_PATH=$libdir "$tmp/consumer" || fail "the program built with the uninstalled .pc failed"
echo "ok: built and ran a program with PKG_CONFIG_PATH=$PKG_CONFIG_PATH: $cflags $libs"
