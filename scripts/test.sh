#!/usr/bin/env bash
# Installs dependencies, builds, and runs the default test suite (everything but label `slow`).
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
cd "$root/build"
ctest --output-on-failure -LE slow -j"$(nproc)" "$@"
