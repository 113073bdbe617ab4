#!/usr/bin/env bash
# The front door: install dependencies, build, run `segheap demo`.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
bash "$root/scripts/install-deps.sh"
bash "$root/scripts/build.sh"
cd "$root"
exec "$root/build/segheap" demo "$@"
