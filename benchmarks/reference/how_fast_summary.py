#!/usr/bin/python3
"""Summary of benchmarks/reference/how_fast.sh: one line per comparison (row, case, threads).

    /usr/bin/python3 benchmarks/reference/how_fast_summary.py [how_fast.csv] [--date YYYY-MM-DD] [--plot out.png]

For each side: the fastest and the median whole-process time and time inside the engine; the
ratio reference / pore2field fastest against fastest (the headline) and the median of the
ratios pair by pair (the runs of one round); the results side by side (K, porosity or
settlement), which say the two did the same work. Prints a Markdown table. Default: the newest
date in the file.
"""
import argparse
import csv
import statistics as st
import sys
from collections import defaultdict


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument('csv', nargs='?', default='benchmarks/results/how_fast.csv')
    ap.add_argument('--date')
    ap.add_argument('--plot')
    a = ap.parse_args()
    rows = list(csv.DictReader(open(a.csv)))
    if not rows:
        sys.exit(f'{a.csv}: no rows')
    date = a.date or max(r['date'] for r in rows)
    rows = [r for r in rows if r['date'] == date]
    groups = defaultdict(lambda: defaultdict(dict))
    for r in rows:
        groups[(r['row'], r['case'], int(r['threads']))][r['code']][int(r['round'])] = r
    print(f'date {date}, {a.csv}\n')
    print('| row | case | threads | runs | pore2field process fastest / median [s] | engine fastest / median [s] '
          '| Yade process fastest / median [s] | engine fastest / median [s] | ratio fastest vs fastest: process, '
          'engine | pairwise median: process, engine | results (pore2field / Yade) | load |')
    print('|' + '---|' * 12)
    plot = []
    for key in sorted(groups):
        p, y = groups[key]['pore2field'], groups[key]['yade']
        rounds = sorted(set(p) & set(y))
        if not rounds:
            print(f'| {key[0]} | {key[1]} | {key[2]} | no pair | | | | | | | | |')
            continue
        f = lambda side, k: [float(side[r][k]) for r in rounds]
        pp, pe, yp, ye = f(p, 'process_s'), f(p, 'engine_s'), f(y, 'process_s'), f(y, 'engine_s')
        ratio = lambda a, b: min(b) / min(a)
        pair = lambda a, b: st.median(bb / aa for aa, bb in zip(a, b))
        res_p, res_y = f(p, 'result'), f(y, 'result')
        loads = [float(side[r]['load']) for side in (p, y) for r in rounds]
        print(f'| {key[0]} | {key[1]} | {key[2]} | {len(rounds)} + {len(rounds)} '
              f'| {min(pp):.2f} / {st.median(pp):.2f} | {min(pe):.2f} / {st.median(pe):.2f} '
              f'| {min(yp):.2f} / {st.median(yp):.2f} | {min(ye):.2f} / {st.median(ye):.2f} '
              f'| **{ratio(pp, yp):.2f} x**, {ratio(pe, ye):.2f} x | {pair(pp, yp):.2f} x, {pair(pe, ye):.2f} x '
              f'| {res_p[0]:.6g} / {res_y[0]:.6g} | {min(loads):.2f}-{max(loads):.2f} |')
        plot.append((f'{key[0]}\n{key[1]}\n{key[2]} thread{"s" if key[2] > 1 else ""}', ratio(pp, yp), ratio(pe, ye)))
    if a.plot and plot:
        import matplotlib
        matplotlib.use('Agg')
        import matplotlib.pyplot as plt
        fig, ax = plt.subplots(figsize=(max(6, 1.8 * len(plot)), 4.5))
        x = range(len(plot))
        ax.bar([i - 0.2 for i in x], [q[1] for q in plot], 0.4, label='whole process')
        ax.bar([i + 0.2 for i in x], [q[2] for q in plot], 0.4, label='inside the engine')
        ax.axhline(1.0, color='k', lw=0.8)
        ax.set_xticks(list(x))
        ax.set_xticklabels([q[0] for q in plot], fontsize=7)
        ax.set_ylabel('Yade time / pore2field time (fastest of each)')
        ax.set_title(f'pore2field against Yade 2023.02a, same input and threads ({date})')
        ax.legend()
        fig.tight_layout()
        fig.savefig(a.plot, dpi=120)


if __name__ == '__main__':
    main()
