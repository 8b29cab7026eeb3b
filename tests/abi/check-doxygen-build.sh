#!/usr/bin/env bash
# The HTML reference as `meson compile -C build docs` builds it (the
# configured docs/Doxyfile, Graphviz only if meson found dot), from a clean
# output directory: Doxygen prints no error or warning line, writes its
# warnings log, and the main page is the README.
# Usage: check-doxygen-build.sh DOXYFILE
set -euo pipefail
doxyfile=$1
command -v doxygen >/dev/null || { echo "SKIP: doxygen not found (Debian: apt-get install doxygen)"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir "$tmp/logdir"
# The configured file, with only the output and log places moved here.
{ cat "$doxyfile"; echo "OUTPUT_DIRECTORY = $tmp/api"; echo "WARN_LOGFILE = $tmp/logdir/warnings.log"; } \
    >"$tmp/Doxyfile"
doxygen "$tmp/Doxyfile" >"$tmp/out.log" 2>&1 || { cat "$tmp/out.log"; echo "FAIL: doxygen exited non-zero"; exit 1; }
if grep -i -E 'error|warning|cannot|not found|problem' "$tmp/out.log" "$tmp/logdir/warnings.log"; then
    echo "FAIL: Doxygen printed the lines above"
    exit 1
fi
[ -f "$tmp/logdir/warnings.log" ] || { echo "FAIL: no warnings log written"; exit 1; }
index=$tmp/api/html/index.html
[ -f "$index" ] || { echo "FAIL: no html/index.html"; exit 1; }
for text in "Quick start" "Using the library" "Installing and linking"; do
    grep -q "$text" "$index" || { echo "FAIL: the main page lacks the README's \"$text\""; exit 1; }
done
dot=$(sed -n 's/^HAVE_DOT *= *//p' "$doxyfile")
echo "ok: HTML reference built (HAVE_DOT=$dot), no error or warning line, README as main page"
