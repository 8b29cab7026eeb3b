#!/usr/bin/env bash
# Fresh-venv install test (README of bindings/python): Debian's Python, a new
# venv that sees Debian's setuptools, wheel and pip (--system-site-packages),
# `pip install --no-build-isolation --no-index` of a copy of the package
# (offline: no package index is asked), then the installed package is
# imported outside the source tree and its py.typed marker is there.
# Usage: check-venv-install.sh PYTHON PACKAGE_DIR LIBRARY
set -euo pipefail
py=$1 pkg=$2 library=$3
"$py" -c 'import venv, ensurepip' 2>/dev/null || { echo "SKIP: no venv/ensurepip (python3-venv)"; exit 77; }
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# A copy: pip builds in the tree it is given, and the source tree stays clean.
mkdir "$tmp/src"
cp -r "$pkg/pyproject.toml" "$pkg/README.md" "$pkg/dieselsim" "$tmp/src/"
rm -rf "$tmp/src/dieselsim/__pycache__"
"$py" -m venv --system-site-packages "$tmp/env"
PIP_NO_INDEX=1 PIP_DISABLE_PIP_VERSION_CHECK=1 "$tmp/env/bin/python" -m pip install -q \
    --no-build-isolation --no-index "$tmp/src" >"$tmp/pip.log" 2>&1 ||
    { cat "$tmp/pip.log"; echo "FAIL: pip install --no-build-isolation --no-index"; exit 1; }
cd "$tmp"
DIESELSIM_LIBRARY=$library "$tmp/env/bin/python" - <<'PY'
import os, sys
import dieselsim, dieselsim.sweep
here = os.path.dirname(dieselsim.__file__)
assert here.startswith(sys.prefix), (here, sys.prefix)          # the venv's copy
assert os.path.exists(os.path.join(here, "py.typed")), "py.typed not installed"
assert dieselsim.__version__ == dieselsim.version_string(), dieselsim.__version__
ctx = dieselsim.Context()
print("ok: dieselsim %s installed in a fresh venv at %s (library %s)"
      % (dieselsim.__version__, here, dieselsim.version_string()))
PY
# (the whole output first: grep -q would close the pipe on pip)
shown=$("$tmp/env/bin/python" -m pip show dieselsim)
grep -q '^Version: ' <<<"$shown" || { echo "FAIL: pip show: $shown"; exit 1; }
