#!/usr/bin/env bash
# Produces the CasADi peer of the benchmarks:
#   bench/peer/out/venv/           a Python venv with casadi (pinned below)
#   bench/peer/out/crane_casadi.c  CasADi's generated C for M and c (compiled by build.rs)
#   bench/peer/out/crane_casadi_lin.c  the same for the linearization (A, B, E, q'') and
#                                  the residual's partial derivatives (compiled by build.rs)
#   bench/peer/out/peer.json       CasADi's derive/emit times and op counts, crane and chain,
#                                  and SymPy's for the chain as far as SYMPY_BUDGET allows
# Everything goes to bench/peer/out/, which git ignores. Re-running is cheap.
#
# Usage: bench/peer/setup.sh [options of casadi_crane.py, e.g. --kmax 12 --repeat 5]
# Environment: SKIP_SYMPY=1 skips the SymPy peer (derive + emit only, a few minutes);
# SYMPY_BUDGET (s, default 20) stops its chain after the first K slower than that.
# Needs python3 with venv and network access to PyPI (first run only).
set -euo pipefail

CASADI_VERSION="3.8.2"
SYMPY_VERSION="1.14.0"

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
out="$here/out"
venv="$out/venv"
python="${PYTHON:-python3}"

mkdir -p "$out"
if [ ! -x "$venv/bin/python" ]; then
    "$python" -m venv "$venv"
fi
if ! "$venv/bin/python" -c "import casadi, sys; sys.exit(casadi.__version__ != '$CASADI_VERSION')" 2>/dev/null; then
    "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "casadi==$CASADI_VERSION"
fi

"$venv/bin/python" "$here/casadi_crane.py" --out "$out" "$@"

if [ "${SKIP_SYMPY:-0}" != "1" ]; then
    if ! "$venv/bin/python" -c "import sympy, sys; sys.exit(sympy.__version__ != '$SYMPY_VERSION')" 2>/dev/null; then
        "$venv/bin/python" -m pip install --quiet --disable-pip-version-check "sympy==$SYMPY_VERSION"
    fi
    "$venv/bin/python" "$here/sympy_crane.py" --out "$out" --budget "${SYMPY_BUDGET:-20}"
fi
echo "peer ready; now: cargo run --release -p bench --bin eom  (and --bin linearization; or cargo bench -p bench)"
