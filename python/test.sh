#!/usr/bin/env bash
# The Python module's tests: build it with maturin into a virtual environment (created here,
# with maturin, numpy and pytest installed into it if missing) and run pytest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
venv="${SONINE_VENV:-$here/../target/python-venv}"
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --disable-pip-version-check maturin numpy pytest
# a member of the workspace: its target directory is the workspace's, so sonine and its
# dependencies built for the tests are reused
(cd "$here" && VIRTUAL_ENV="$venv" PATH="$venv/bin:$PATH" maturin develop --release --quiet)
"$venv/bin/python" -m pytest -q "$here/tests"
