#!/usr/bin/env python3
"""Tables of docs/view-sweep.md from bench_view_sweep's output (stdin): per stripe angle and
noise, per view, per joint, and online picking per stripe angle and noise.
'good' (a job): every control point the truth sees is measured, every one it does not see is
missed, the measured ones within 0.2 mm across and 0.5 mm along where constrained, and the
verdict proceed where every point is seen. 'wrong': proceed, but a measured point outside those
bounds. Online 'good': every pick made where the truth sees the seam, refused where not, within
0.2 mm; 'wrong': a pick made more than 0.2 mm off the seam."""
import statistics
import sys
from collections import OrderedDict

rows, online = [], []
for line in sys.stdin:
    f = [x.strip() for x in line.strip().strip('|').split('|')]
    if len(f) != 13 or f[0] not in ('view', 'online'):
        continue
    elev, azim, stripe = f[2].split('/')
    seen, total = (int(x) for x in f[5].rstrip('!').split('/'))
    r = dict(joint=f[1], view=f'{elev}° / {azim}°', stripe=int(stripe), sigma=int(f[3]), seen=seen, total=total,
             coverage=float(f[6]), across=float(f[7]), along=float(f[8].split()[0]), constrained='(u)' not in f[8],
             verdict=f[9], ms=float(f[12]), mismatch=f[5].endswith('!'))
    (rows if f[0] == 'view' else online).append(r)


def within(r):
    return r['across'] <= 0.2 and (not r['constrained'] or r['along'] <= 0.5)


def measured_where_seen(r):
    # No point seen and missed, none unseen and measured ('!' in the row), the worst measured
    # point within the bounds.
    return not r['mismatch'] and within(r)


def tally(group):
    good = wrong = proceed = seen_all = 0
    across = []
    for r in group:
        proceed += r['verdict'] == 'proceed'
        good += measured_where_seen(r) and (r['verdict'] == 'proceed' or r['seen'] < r['total'])
        wrong += r['verdict'] == 'proceed' and not within(r)
        seen_all += r['seen'] == r['total']
        if r['coverage'] > 0:
            across.append(r['across'])
    med = statistics.median(across) if across else float('nan')
    return f"| {len(group)} | {seen_all} | {good} | {proceed} | {wrong} | {med:.3f} |"


def tally_online(group):
    good = sum(measured_where_seen(r) for r in group)
    wrong = sum(r['coverage'] > 0 and r['across'] > 0.2 for r in group)
    refused = sum(r['mismatch'] for r in group)
    across = [r['across'] for r in group if r['coverage'] > 0]
    med = statistics.median(across) if across else float('nan')
    return f"| {len(group)} | {good} | {wrong} | {refused} | {med:.3f} |"


head = ("| cases | every point seen (truth) | meet every criterion | proceed | proceed wrongly (> 0.2 mm across, "
        "or > 0.5 mm along where constrained) | median worst across mm (measured points) |")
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
print()
if online:
    print("| online, stripes to the seam, noise σ | cases | every pick made where seen, refused where not, "
          "within 0.2 mm | a pick > 0.2 mm off the seam | a seen point refused or an unseen one picked | "
          "median worst across mm |")
    print("|---|---|---|---|---|---|")
    groups = OrderedDict()
    for r in sorted(online, key=lambda r: (r['stripe'], r['sigma'])):
        groups.setdefault(f"{r['stripe']}°, σ {r['sigma']}", []).append(r)
    for k, g in groups.items():
        print(f"| {k} {tally_online(g)}")
    print(f"| all {tally_online(online)}")
