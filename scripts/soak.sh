#!/usr/bin/env bash
# Soak test (not in CI): 16 robots on a 64x64 maze, grid executor at full speed, for SECONDS
# (default 3600). Samples the process's memory every 30 s into OUT.csv and fails if it grew by more
# than 20 % after the first 5 minutes, or if stderr has anything but --max-steps reports.
# Usage: scripts/soak.sh [SECONDS] [OUT_PREFIX]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-3600}
out=${2:-build/soak}
cli=${COOPDYNA_CLI:-build/app/coopdyna-cli}
[ -x "$cli" ] || { echo "soak: build first (scripts/test.sh)"; exit 1; }
mkdir -p "$(dirname "$out")"
"$cli" maze generate --kind random --rows 64 --cols 64 --density 0.2 --robots 16 --seed 7 --out "$out.maze"
# Many short runs: every run starts from empty tables, so the soak exercises set-up and tear-down
# as well as learning; the CSV grows on disk, not in memory.
"$cli" experiment --maze "$out.maze" --robots 16 --trials 3 --runs 1000000 --gamma 0.97 \
  --max-steps 20000 --csv "$out.legs.csv" >"$out.stdout" 2>"$out.stderr" &
pid=$!
echo "time_s,rss_kb,legs" >"$out.csv"
start=$(date +%s)
while kill -0 "$pid" 2>/dev/null; do
  now=$(( $(date +%s) - start ))
  rss=$(awk '/VmRSS/ {print $2}' /proc/$pid/status 2>/dev/null || echo 0)
  legs=0
  [ -f "$out.legs.csv" ] && legs=$(( $(wc -l <"$out.legs.csv") - 1 ))
  echo "$now,$rss,$legs" >>"$out.csv"
  [ "$now" -ge "$seconds" ] && break
  sleep 30
done
kill "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
python3 - "$out.csv" "$out.stderr" <<'PY'
import csv, sys
rows = [r for r in csv.DictReader(open(sys.argv[1])) if int(r["rss_kb"]) > 0]
late = [r for r in rows if int(r["time_s"]) >= 300] or rows
third = max(1, len(late) // 3)
first = max(int(r["rss_kb"]) for r in late[:third])
peak = max(int(r["rss_kb"]) for r in late[-third:])
errors = open(sys.argv[2]).read().strip()
# --max-steps reports are expected on a large maze; anything else is an error.
unexpected = [l for l in errors.splitlines() if "reached --max-steps" not in l]
print(f"soak: {rows[-1]['time_s']} s, {rows[-1]['legs']} legs, rss peak {first} kB in the first third "
      f"after warm-up, {peak} kB in the last; stderr lines {len(errors.splitlines())} "
      f"({len(unexpected)} unexpected)")
sys.exit(0 if peak <= first * 1.20 and not unexpected else 1)
PY
