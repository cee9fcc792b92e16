#!/usr/bin/env python3
# The table of docs/planners.md, "The project's default planner": mean leg per trial (over runs,
# robots and both legs), total steps per run and capped legs of each variant of
# studies/project-default.json. Usage: project-default-table.py SWEEP.csv
import csv,collections,sys
rows=list(csv.DictReader(open(sys.argv[1])))
by=collections.defaultdict(list)
for r in rows: by[r['variant']].append(r)
print("| arena | rules (planner) | trial 1 | 2 | 3 | 4 | 5 | total steps per run | capped legs |")
print("|---|---|---|---|---|---|---|---|---|")
for v in sorted(by, key=lambda v:(v.split(' / ')[0], (0 if 'default)' in v else 1 if 'with dyna' in v else 2))):
    rs=by[v]; arena,rule=v.split(' / ')
    cap=int(rs[0]['max_steps'])
    per=collections.defaultdict(list)
    for r in rs: per[int(r['trial'])].append(int(r['steps']))
    runs=len(set(r['run'] for r in rs))
    tot=sum(int(r['steps']) for r in rs)/runs
    capped=sum(1 for r in rs if int(r['steps'])>=cap)
    cells=[]
    for t in range(1,6):
        x=per.get(t,[])
        cells.append(f"{sum(x)/len(x):,.1f}" if x else "—")
    print(f"| {arena} | {rule} | "+" | ".join(cells)+f" | {tot:,.0f} | {capped} |")
