#!/usr/bin/env bash
# Set up (tools/setup.sh), configure and build the project in BUILD_DIR (default: build).
set -euo pipefail
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/.." && pwd)
build=${BUILD_DIR:-$root/build}
"$here/setup.sh" "$build"
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
fi
cmake --build "$build" --parallel "$(nproc)" >"$build/build.log" 2>&1 || {
    cat "$build/build.log"
    echo "build failed (log: $build/build.log)" >&2
    exit 1
}
