#!/usr/bin/env bash
# Reproduce the paper in one command on a fresh clone: install what is missing, build, and run
# tools/paper/reproduce.py through the FMUs and the master. Writes build/paper/report.md and the
# figures. Extra arguments go to reproduce.py (e.g. --sensitivity, --quick, --threads 1).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${BUILD_DIR:-$root/build}
BUILD_DIR=$build "$here/build.sh"
exec "$build/venv/bin/python" "$here/paper/reproduce.py" --out "$build/paper" --build "$build" \
    --threads "$(nproc)" "$@"
