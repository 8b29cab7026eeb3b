#!/usr/bin/env bash
# The static libdieselsim.a with a private GSL (default_library=static with
# bundle_gsl): one partial link (ld -r) of every object of the library and of
# the libgsl.a members they need, then every global symbol that is not in the
# version script localized (objcopy --keep-global-symbols), so the archive
# defines the public ds_* functions and nothing else: a host that links it
# gets no gsl_* symbols, and its own GSL (and error handler) stays apart from
# the library's copy, as with the shared library's version script.
# Usage: prelink-static.sh OUT.a OBJECTS.a LIBGSL.a VERSION_SCRIPT LD OBJCOPY AR
set -euo pipefail
out=$1 objects=$2 gsl=$3 map=$4 ld=$5 objcopy=$6 ar=$7
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
sed -n 's/^[[:space:]]*\(ds_[A-Za-z0-9_]*\);.*/\1/p' "$map" | sort -u >"$tmp/keep"
[ -s "$tmp/keep" ] || { echo "prelink-static: no symbols in $map" >&2; exit 1; }
"$ld" -r -o "$tmp/dieselsim.o" --whole-archive "$objects" --no-whole-archive "$gsl"
"$objcopy" --keep-global-symbols="$tmp/keep" "$tmp/dieselsim.o"
rm -f "$out"
"$ar" rcs "$out" "$tmp/dieselsim.o"
