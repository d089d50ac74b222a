#!/usr/bin/env bash
# Main job on the bundled data: installs what is missing, builds the release
# preset and runs `railval demo` (outputs in out/demo/).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target railval -j "$(nproc)"
./build/release/apps/railval demo --out out/demo "$@"
