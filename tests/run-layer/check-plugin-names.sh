#!/usr/bin/env bash
# Issue 26's plug-in check: outside tests and docs, a planner's or deadlock rule's name stands
# only in its own files and in its one registration line (a registry reads the rest). Scans the
# strings of the C++ sources below engine/, devices/, widgets/, app/ and benchmarks/ (comments and
# #include lines left out) for each registered name as a whole word; prints every other place.
# Usage: tests/run-layer/check-plugin-names.sh
set -euo pipefail
root=$(cd "$(dirname "$0")/../.." && pwd)
cd "$root"
# NAME -> the files that may name it (its own file pair, and the header with the paper's planner
# name that DynaParameters' default reads).
declare -A OWN=(
  [dyna-pi]="engine/planners/DynaPiPlannerName.h engine/planners/DynaPiPlanner.h engine/planners/DynaPiPlanner.cpp"
  [dyna-q]="engine/planners/DynaQPlanner.h engine/planners/DynaQPlanner.cpp"
  [dyna-q-plus]="engine/planners/DynaQPlusPlanner.h engine/planners/DynaQPlusPlanner.cpp"
  [prioritized]="engine/planners/PrioritizedPlanner.h engine/planners/PrioritizedPlanner.cpp"
  [yield]="engine/team/YieldDeadlockRule.h engine/team/YieldDeadlockRule.cpp"
  [random]="engine/team/RandomDeadlockRule.h engine/team/RandomDeadlockRule.cpp"
)
# Places where the same word means something else, each with its reason.
declare -A OTHER=(
  [random]="engine/grid/MazeGenerator.cpp app/cli/SweepPlan.cpp app/cli/MazeCommand.cpp" # the maze kind "random"
)
found=0
for name in "${!OWN[@]}"; do
  while IFS= read -r file; do
    case " ${OWN[$name]} ${OTHER[$name]:-} " in *" $file "*) continue ;; esac
    # Strings only: comments and #include lines removed, then a quoted text holding the word.
    hits=$(sed -E -e 's#(^|[[:space:]])//.*$##' -e 's/^[[:space:]]*#include.*$//' "$file" |
      grep -nP "\"[^\"]*(?<![A-Za-z0-9_-])${name}(?![A-Za-z0-9_-])[^\"]*\"" || true)
    if [ -n "$hits" ]; then
      echo "$file names '$name':"
      echo "$hits" | sed 's/^/  /'
      found=$((found + 1))
    fi
  done < <(find engine devices widgets app benchmarks -name '*.cpp' -o -name '*.h' | sort)
done
if [ $found -gt 0 ]; then
  echo "plug-in names: $found files name a planner or deadlock rule outside its own files"
  exit 1
fi
echo "plug-in names: each planner and deadlock rule is named only in its own files"
