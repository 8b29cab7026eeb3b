#!/usr/bin/env bash
# Subproject test (docs/abi.md): a temporary outside meson project takes
# libdieselsim as subprojects/dieselsim (a link to this source tree) through
# dependency('dieselsim'), served by the meson.override_dependency() of the
# top meson.build, builds tests/install/consumer.c and runs it; twice:
# - shared, with the library's default options: none of its tests, fuzzers,
#   benchmarks, examples or docs is built, and the parent's `meson test`
#   lists only the parent's own test;
# - static (default_library=static): libdieselsim.a defines exactly the
#   version script's ds_* symbols (nm), its GSL copy is local, and the
#   consumer executable holds no global gsl_* symbol.
# Usage: check-subproject.sh SOURCE_ROOT MESON BUNDLE_GSL(true|false)
set -euo pipefail
src=$1 meson=$2 bundle=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
mkdir -p "$tmp/outer/subprojects"
ln -s "$(cd "$src" && pwd)" "$tmp/outer/subprojects/dieselsim"
cp "$src/tests/install/consumer.c" "$tmp/outer/"
cat >"$tmp/outer/meson.build" <<MESON
project('vehicle_sim', 'c', default_options: ['c_std=c99'])
dieselsim_dep = dependency('dieselsim', fallback: 'dieselsim',
                           default_options: ['bundle_gsl=$bundle'])
consumer = executable('consumer', 'consumer.c', dependencies: dieselsim_dep)
test('parent_own_test', consumer)
MESON

build() { # NAME [meson setup options...]
    local b=$tmp/$1
    shift
    # --force-fallback-for: use the subproject even if a dieselsim.pc is installed.
    "$meson" setup "$b" "$tmp/outer" --force-fallback-for=dieselsim "$@" >"$b.setup.log" ||
        { cat "$b.setup.log"; exit 1; }
    grep -q "Dependency dieselsim found: YES .*(overridden)" "$b.setup.log" ||
        { cat "$b.setup.log"; fail "dieselsim not taken from the subproject"; }
    "$meson" compile -C "$b" >"$b.compile.log" || { cat "$b.compile.log"; exit 1; }
    "$b/consumer" >/dev/null || fail "the consumer ($*) failed"
}

build shared
b=$tmp/shared
tests=$("$meson" test -C "$b" --list --no-rebuild 2>/dev/null | grep -v -e "^ninja:" -e "^$" || true)
[ "$tests" = parent_own_test ] || fail "the parent's meson test lists: $(echo $tests)"
# Nothing of the library's but the library itself (and its build-time table generator).
extra=$(ninja -C "$b" -t targets all | sed -n 's/^\(subprojects\/dieselsim\/[^:]*\): \(c_LINKER\|cpp_LINKER\).*/\1/p' |
    grep -v -e 'lib/libdieselsim\.so' -e 'gen_dissociation_table' -e 'libdieselsim_internal' || true)
[ -z "$extra" ] || fail "the subproject links more than the library: $(echo $extra)"
echo "ok: shared subproject: 1 test listed (the parent's), no test, fuzzer, example or benchmark built"

build static -Ddefault_library=static
a=$(find "$tmp/static/subprojects/dieselsim" -name libdieselsim.a)
[ -n "$a" ] || fail "no libdieselsim.a"
nm -g --defined-only "$a" | awk 'NF == 3 {print $3}' | sort >"$tmp/defined"
sed -n 's/^[[:space:]]*\(ds_[A-Za-z0-9_]*\);.*/\1/p' "$src/lib/dieselsim.map" | sort -u >"$tmp/public"
if [ "$bundle" = true ]; then
    diff "$tmp/public" "$tmp/defined" >"$tmp/diff" ||
        { head -20 "$tmp/diff"; fail "libdieselsim.a defines other global symbols than the public ds_*"; }
    gsl=$(nm "$tmp/static/consumer" | awk '$2 ~ /^[TDBR]$/ && $3 ~ /^gsl_/' | wc -l)
    [ "$gsl" -eq 0 ] || fail "the static consumer exports $gsl gsl_* symbols"
    echo "ok: static subproject: libdieselsim.a defines exactly the $(wc -l <"$tmp/public") public ds_* symbols, the consumer no gsl_*"
else
    other=$(grep -vc '^ds_' "$tmp/defined" || true)
    [ "$other" -eq 0 ] || fail "libdieselsim.a defines $other symbols outside ds_*"
    echo "ok: static subproject (system GSL): libdieselsim.a defines only ds_* symbols"
fi
