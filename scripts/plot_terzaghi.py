#!/usr/bin/python3
"""Consolidation against Terzaghi: settlement curve and pore-pressure profiles.

    /usr/bin/python3 scripts/plot_terzaghi.py p2f_out/oedometer_consolidate.csv docs/terzaghi.png

Reads the time series a `consolidation` stage writes (with `reference: true`): time,
settlement, top/bottom stress, pressure_layer<i> and terzaghi_settlement, terzaghi_layer<i>.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def main(csv, png):
    data = np.genfromtxt(csv, delimiter=",", names=True)
    names = data.dtype.names
    layers = sorted(n for n in names if n.startswith("pressure_layer"))
    if "terzaghi_settlement" not in names:
        sys.exit(f"{csv}: no Terzaghi columns (run the stage with reference: true)")
    t = data["time"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.2))
    a.plot(t * 1e3, data["settlement"] * 1e6, "o", ms=2.5, label="pore2field (DEM-PFV)")
    a.plot(t * 1e3, data["terzaghi_settlement"] * 1e6, "-", label="Terzaghi (measured M, K)")
    a.set_xlabel("time since the load step [ms]")
    a.set_ylabel("settlement [µm]")
    a.legend()
    a.grid(alpha=0.3)
    n = len(layers)
    z = (np.arange(n) + 0.5) / n  # layer centres, fraction of the height
    load = np.nanmax([data[f"terzaghi_layer{i}"].max() for i in range(n)])
    for frac, colour in zip((0.05, 0.15, 0.3, 0.5, 0.8), ("C0", "C1", "C2", "C3", "C4")):
        i = int(np.argmin(np.abs(t - frac * t[-1])))
        sim = np.array([data[f"pressure_layer{l}"][i] for l in range(n)])
        ref = np.array([data[f"terzaghi_layer{l}"][i] for l in range(n)])
        b.plot(sim / load, z, "o", color=colour, ms=4)
        b.plot(ref / load, z, "-", color=colour, label=f"t = {t[i] * 1e3:.1f} ms")
    b.set_xlabel("excess pore pressure / load [-]")
    b.set_ylabel("height / H [-] (drained at 1)")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    b.set_title("dots: pore2field layer means; lines: Terzaghi", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, dpi=120)


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit(__doc__)
    main(sys.argv[1], sys.argv[2])
