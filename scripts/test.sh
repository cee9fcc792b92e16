#!/usr/bin/env bash
# Configures, builds and runs every test (ctest). Used by the README and by CI.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset default
cmake --build --preset default -j "$(nproc)"
# Timing-sensitive tests (UI latency, E-STOP on the wire, pty reconnection) run serially (RUN_SERIAL).
# No test is retried: a test that fails once is a bug to fix at its cause (docs/reliability.md).
ctest --preset default -j "$(nproc)"
