#!/usr/bin/env bash
# The main command: install what is missing, build, and run the main job on the built-in defaults.
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${BUILD_DIR:-$root/build}
BUILD_DIR=$build "$here/build.sh"
exec "$build/tools/hsu-static" "$@"
