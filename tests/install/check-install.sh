#!/usr/bin/env bash
# Install test (docs/abi.md): configures the source tree into a temporary
# prefix, installs it, checks the layout (headers, soname and symlinks,
# dieselsim.pc) and builds an outside program with
# `pkg-config --cflags --libs dieselsim`.
# Usage: check-install.sh SOURCE_ROOT MESON CC BUNDLE_GSL(true|false)
set -euo pipefail
src=$1 meson=$2 cc=$3 bundle=$4 # cc may be several words (ccache cc)
for tool in pkg-config readelf; do
    command -v $tool >/dev/null || { echo "SKIP: $tool not found"; exit 77; }
done
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

"$meson" setup "$tmp/build" "$src" --prefix="$tmp/prefix" -Dtests=disabled -Dexamples=false \
    -Ddocs=disabled -Dbundle_gsl="$bundle" >"$tmp/setup.log" || { cat "$tmp/setup.log"; exit 1; }
"$meson" compile -C "$tmp/build" >"$tmp/compile.log" || { cat "$tmp/compile.log"; exit 1; }
"$meson" install -C "$tmp/build" --quiet
p=$tmp/prefix

# Headers: exactly the public ones, under include/dieselsim/.
diff <(cd "$src/include/dieselsim" && ls) <(cd "$p/include/dieselsim" && ls) ||
    fail "installed headers differ from include/dieselsim"
[ "$(ls "$p/include")" = dieselsim ] || fail "something else installed in include/: $(ls "$p/include")"
echo "ok: headers in include/dieselsim/ ($(ls "$p/include/dieselsim" | wc -l) files)"

# The library: real file with the full version, soname link, development link.
pc=$(find "$p" -name dieselsim.pc)
[ -n "$pc" ] || fail "dieselsim.pc not installed"
libdir=$(dirname "$(dirname "$pc")")
version=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --modversion dieselsim)
major=${version%%.*}
real=$libdir/libdieselsim.so.$version
[ -f "$real" ] && [ ! -L "$real" ] || fail "$real missing"
[ "$(readlink "$libdir/libdieselsim.so.$major")" = "libdieselsim.so.$version" ] ||
    fail "libdieselsim.so.$major does not point to libdieselsim.so.$version"
[ "$(readlink "$libdir/libdieselsim.so")" = "libdieselsim.so.$major" ] ||
    fail "libdieselsim.so does not point to libdieselsim.so.$major"
soname=$(readelf -d "$real" | sed -n 's/.*(SONAME).*\[\(.*\)\]/\1/p')
[ "$soname" = "libdieselsim.so.$major" ] || fail "soname is '$soname'"
echo "ok: $(basename "$real"), soname $soname, symlinks .so.$major and .so"
if readelf -d "$real" | grep -q 'NEEDED.*libgsl\.so'; then
    [ "$bundle" = false ] || fail "bundled build needs libgsl.so"
fi

# dieselsim.pc: nothing to add for a shared link; GSL only when not bundled.
export PKG_CONFIG_PATH=$(dirname "$pc")
pkg-config --validate dieselsim || fail "dieselsim.pc does not validate"
libs=$(echo $(pkg-config --libs dieselsim))
[ "$libs" = "-L$libdir -ldieselsim" ] || fail "Libs: '$libs'"
req=$(echo $(pkg-config --print-requires-private dieselsim))
static=$(echo $(pkg-config --static --libs dieselsim))
# a token ending in .a (the temporary prefix's own name may hold ".a": mktemp's tmp.XXXXXXXXXX)
for tok in $static; do
    case $tok in *.a) fail "Libs.private names a static archive: $static" ;; esac
done
if [ "$bundle" = true ]; then
    [ -z "$req" ] || fail "bundled GSL, yet Requires.private: $req"
    case " $static " in *" -lgslcblas "*) ;; *) fail "--static lacks -lgslcblas: $static" ;; esac
    case " $static " in *" -lgsl "*) fail "--static names -lgsl, which is bundled" ;; esac
else
    [ "$req" = gsl ] || fail "system GSL, yet Requires.private: '$req'"
fi
echo "ok: dieselsim.pc: Libs '$libs', Requires.private '${req}', --static '$static'"

# An outside program, compiled and linked only with what pkg-config says.
# shellcheck disable=SC2046
$cc -std=c99 -pedantic -Wall -Wextra -Werror "$src/tests/install/consumer.c" \
    $(pkg-config --cflags --libs dieselsim) -o "$tmp/consumer"
LD_LIBRARY_PATH=$libdir "$tmp/consumer" || fail "the outside program failed"
echo "ok: outside program built with pkg-config --cflags --libs dieselsim"
