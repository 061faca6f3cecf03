#!/usr/bin/python3
"""PFV against the lattice-Boltzmann ground truth (benchmarks/lbm/run.sh's CSV).
For each packing: K_LBM(R) extrapolated to R -> infinity (K = K_inf + b R^-p; p from the three
finest resolutions when they give 0.5 <= p <= 3, else first order through the two finest), the
observed order, and every model's error against K_inf. Prints a markdown table and draws
(left) K / K_inf against 1/R with PFV and the correlations, (right) error against wall time.
   /usr/bin/python3 scripts/plot_lbm_truth.py benchmarks/results/lbm_truth.csv docs/validation_truth.png"""
import csv, sys, collections, math
import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt

rows = list(csv.DictReader(open(sys.argv[1])))
cases = collections.OrderedDict()
for r in rows:
    cases.setdefault(r["case"], []).append(r)


def order(R, K):
    """Observed order p from three resolutions (bisection on the ratio of differences)."""
    (r1, k1), (r2, k2), (r3, k3) = zip(R, K)
    if (k1 - k2) * (k2 - k3) <= 0:
        return None
    target = (k1 - k2) / (k2 - k3)
    f = lambda p: (r1 ** -p - r2 ** -p) / (r2 ** -p - r3 ** -p) - target
    lo, hi = 0.2, 4.0
    if f(lo) * f(hi) > 0:
        return None
    for _ in range(80):
        mid = 0.5 * (lo + hi)
        if f(lo) * f(mid) <= 0:
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi)


summary = []
for c, rs in cases.items():
    lbm = sorted((float(r["resolution"]), float(r["K"]), float(r["process_s"]), r) for r in rs if r["model"] == "lbm")
    pfv = [r for r in rs if r["model"] == "pfv"]
    if len(lbm) < 2 or not pfv:
        continue
    R = [x[0] for x in lbm]; K = [x[1] for x in lbm]
    p = order(R[-3:], K[-3:]) if len(lbm) >= 3 else None
    if p is not None and 0.5 <= p <= 3:
        r2, r3 = R[-2], R[-1]; k2, k3 = K[-2], K[-1]
        b = (k2 - k3) / (r2 ** -p - r3 ** -p)
        K_inf = k3 - b * r3 ** -p; how = f"p = {p:.2f}"
    else:
        r2, r3 = R[-2], R[-1]; k2, k3 = K[-2], K[-1]
        b = (k2 - k3) / (1 / r2 - 1 / r3)
        K_inf = k3 - b / r3; how = "first order" + (f" (observed p = {p:.2f})" if p else " (no monotone order)")
    # The first-order extrapolation through the two finest lattices bounds how far K_inf can move.
    K_inf1 = K[-1] - (K[-2] - K[-1]) / (1 / R[-2] - 1 / R[-1]) / R[-1]
    P = pfv[0]
    summary.append(dict(case=c, n=int(P["n_spheres"]), M=float(P["fine_mass_ratio"]), porosity=float(P["porosity"]),
                        R=R, K=K, times=[x[2] for x in lbm], K_inf=K_inf, how=how, K_pfv=float(P["K"]),
                        t_pfv=float(P["process_s"]), K_kc=float(P["kozeny_carman_K"]), K_vdh=float(P["van_der_hoef_K"]),
                        finest_change=abs(k3 - k2) / k3, K_inf1=K_inf1))

summary.sort(key=lambda s: (s["n"], s["M"]))
print("| packing | spheres | M | porosity | LBM K at R = ... [m^2] | K_inf (extrapolation) | first-order K_inf | PFV / K_inf | LBM finest / K_inf | Kozeny-Carman / K_inf | van der Hoef / K_inf | PFV s | LBM finest s |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for s in summary:
    ks = ", ".join(f"{r:g}: {k:.3e}" for r, k in zip(s["R"], s["K"]))
    print(f"| {s['case']} | {s['n']} | {s['M']:g} | {s['porosity']:.3f} | {ks} | {s['K_inf']:.3e} ({s['how']}) | "
          f"{s['K_inf1']:.3e} | {s['K_pfv'] / s['K_inf']:.3f} | {s['K'][-1] / s['K_inf']:.3f} | {s['K_kc'] / s['K_inf']:.3f} | "
          f"{s['K_vdh'] / s['K_inf']:.3f} | {s['t_pfv']:.2f} | {s['times'][-1]:.0f} |")

fig, (a1, a2, a3) = plt.subplots(1, 3, figsize=(16.5, 4.6))
for i, s in enumerate(summary):
    col = f"C{i}"
    inv = [1 / r for r in s["R"]]
    a1.plot(inv + [0], [k / s["K_inf"] for k in s["K"]] + [1], "o-", color=col, label=f"{s['case']}: LBM")
    a1.plot([0], [s["K_pfv"] / s["K_inf"]], "s", color=col, ms=8, mfc="none")
    a1.plot([0], [s["K_kc"] / s["K_inf"]], "^", color=col, mfc="none")
    err = lambda k: abs(k / s["K_inf"] - 1) * 100
    a2.plot(s["times"], [err(k) for k in s["K"]], "o-", color=col, label=f"{s['case']}: LBM R = {', '.join(f'{r:g}' for r in s['R'])}")
    a2.plot([s["t_pfv"]], [err(s["K_pfv"])], "s", color=col, ms=9, mfc="none")
    a2.plot([1e-3], [err(s["K_kc"])], "^", color=col, mfc="none")
    a2.plot([1e-3], [err(s["K_vdh"])], "v", color=col, mfc="none")
# Against the fine mass ratio: each model's K over the truth, the bar reaching its ratio to the
# first-order truth (how far the truth could move); filled markers the 1 000-sphere series.
for name, key, mk, dx in (("PFV", "K_pfv", "s", -0.012), ("Kozeny-Carman", "K_kc", "^", 0.0), ("van der Hoef", "K_vdh", "v", 0.012)):
    for series, fill in ((lambda s: s["n"] == 1000, True), (lambda s: s["n"] != 1000, False)):
        pts = [s for s in summary if series(s)]
        if not pts:
            continue
        x = [s["M"] + dx for s in pts]
        y = [s[key] / s["K_inf"] for s in pts]
        hi = [s[key] / s["K_inf1"] - s[key] / s["K_inf"] for s in pts]
        a3.errorbar(x, y, yerr=[[0] * len(pts), hi], fmt=mk, color={"s": "C3", "^": "C0", "v": "C2"}[mk],
                    mfc=None if fill else "none", capsize=2,
                    label=f"{name}, {'1 000 spheres' if fill else '400 / 2 000 spheres'}")
a3.axhline(1.0, color="k", lw=0.8)
a3.set_xlabel("fine mass ratio M")
a3.set_ylabel("K / K_inf (bar: against the first-order truth)")
a3.set_title("each model against the truth, by fine mass ratio", fontsize=8)
a3.legend(fontsize=6)
a1.set_xlabel("1 / R (R = lattice nodes per smallest diameter)")
a1.set_ylabel("K / K_inf (extrapolated LBM)")
a1.set_title("LBM convergence; squares PFV, triangles Kozeny-Carman (at 1/R = 0)", fontsize=8)
a1.legend(fontsize=7)
a2.set_xscale("log"); a2.set_yscale("log")
a2.set_xlabel("wall time of the whole process [s] (correlations drawn at 1e-3 s)")
a2.set_ylabel("|K / K_inf - 1| [%]")
a2.set_title("speed against accuracy: squares PFV, triangles Kozeny-Carman / van der Hoef", fontsize=8)
a2.legend(fontsize=6)
fig.tight_layout()
fig.savefig(sys.argv[2], dpi=120)
