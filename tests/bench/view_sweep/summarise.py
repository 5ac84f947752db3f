#!/usr/bin/env python3
"""Tables of docs/view-sweep.md from bench_view_sweep's output (stdin): per stripe angle and
noise, per view, per joint; 'good' = every control point measured, worst across <= 0.2 mm,
along <= 0.5 mm where constrained, verdict proceed; 'wrong' = proceed but not within those."""
import statistics
import sys
from collections import OrderedDict

rows = []
for line in sys.stdin:
    f = [x.strip() for x in line.strip().strip('|').split('|')]
    if len(f) != 12 or f[0] != 'view':
        continue
    elev, azim, stripe = f[2].split('/')
    along_u = '(u)' in f[7]
    rows.append(dict(joint=f[1], view=f'{elev}° / {azim}°', stripe=int(stripe), sigma=int(f[3]),
                     coverage=float(f[5]), across=float(f[6]), along=float(f[7].split()[0]),
                     constrained=not along_u, verdict=f[8], ms=float(f[11])))


def tally(group):
    good = wrong = proceed = full = 0
    across = []
    for r in group:
        ok = r['across'] <= 0.2 and (not r['constrained'] or r['along'] <= 0.5)
        proceed += r['verdict'] == 'proceed'
        good += r['coverage'] == 1 and ok and r['verdict'] == 'proceed'
        wrong += r['verdict'] == 'proceed' and not ok
        full += r['coverage'] == 1
        if r['coverage'] > 0:
            across.append(r['across'])
    med = statistics.median(across) if across else float('nan')
    return f"| {len(group)} | {good} | {proceed} | {wrong} | {full} | {med:.3f} |"


head = ("| cases | meet every criterion | proceed | proceed wrongly (> 0.2 mm across, or > 0.5 mm along "
        "where constrained) | all points measured | median across mm (measured points) |")
sep = "|---|---|---|---|---|---|---|"
for title, key, subset in [("stripes to the seam, noise σ", lambda r: f"{r['stripe']}°, σ {r['sigma']}", rows),
                           ("view (stripes at 90°): elevation / azimuth", lambda r: r['view'],
                            [r for r in rows if r['stripe'] == 90]),
                           ("joint (stripes at 90°)", lambda r: r['joint'], [r for r in rows if r['stripe'] == 90])]:
    groups = OrderedDict()
    for r in sorted(subset, key=key):
        groups.setdefault(key(r), []).append(r)
    print(f"| {title} {head}")
    print(sep)
    for k, g in groups.items():
        print(f"| {k} {tally(g)}")
    print()
print(f"all single views {tally(rows)}")
print(f"job ms median {statistics.median(r['ms'] for r in rows):.0f}, max {max(r['ms'] for r in rows):.0f}")
