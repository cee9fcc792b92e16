#!/usr/bin/env bash
# Builds the libFuzzer targets with clang and runs each for SECONDS (default 30) on its seed corpus.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-30}
shift || true
cmake -S . -B build-fuzz -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER=clang++ \
  -DCOOPDYNA_FUZZ=ON -DCOOPDYNA_BUILD_TESTS=OFF -DCOOPDYNA_BUILD_BENCHMARKS=OFF -DCOOPDYNA_BUILD_GUI=OFF >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  mapfile -t targets < <(sed -n 's/^coopdyna_fuzzer(\([a-z_0-9]*\) .*/\1/p' tests/fuzz/CMakeLists.txt)
fi
cmake --build build-fuzz -j "$(nproc)" --target "${targets[@]}"
for t in "${targets[@]}"; do
  corpus=tests/fuzz/corpus/${t#fuzz_}
  work=$(mktemp -d)
  echo "fuzz: $t for ${seconds}s (seeds: $corpus)"
  # New inputs go to the scratch folder; the committed seed corpus is only read.
  rc=0
  build-fuzz/tests/fuzz/"$t" -max_total_time="$seconds" -print_final_stats=1 "$work" "$corpus" \
    >"$work.log" 2>&1 || rc=$?
  grep -E "^(stat::number_of_executed_units|stat::new_units_added|==[0-9]+==ERROR|SUMMARY)" "$work.log" || true
  if [ "$rc" -ne 0 ]; then
    tail -40 "$work.log"
    echo "fuzz: $t found a problem (exit $rc); the input is in the log above"
    exit 1
  fi
  rm -rf "$work" "$work.log"
done
