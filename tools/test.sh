#!/usr/bin/env bash
# The test command: install what is missing, build, and run every test (ctest's summary ends it).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${BUILD_DIR:-$root/build}
BUILD_DIR=$build "$here/build.sh"
cd "$build"
exec ctest --output-on-failure --parallel "$(nproc)" --timeout 900
