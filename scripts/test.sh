#!/usr/bin/env bash
# Configures, builds and runs every test (ctest). Used by the README and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default
cmake --build --preset default -j "$(nproc)"
ctest --preset default -j "$(nproc)"
