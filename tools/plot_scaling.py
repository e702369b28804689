#!/usr/bin/python3
"""docs/figures/scaling.png from bench/scaling.sh's points (JSON Lines).

  tools/plot_scaling.py POINTS.jsonl OUT.png [--fits FITS.json]

Four log-log panels: wall time and peak RSS against n (512^2) and against the screen side
(n = 64), live (solid) and replayed (dotted), one colour a method. The expected growth is drawn
beside each (grey dashed): a live frame's time as t0 + a * pixels processed (the compositing
work, linear in the non-blank pixels it touches), a replay's as t0 + b * messages (~ n log n for
binary swap: the events SimGrid simulates), peak RSS as r0 + r1 * n + r2 * pixels processed.
The coefficients are least-squares fits over all methods of one panel; --fits writes them.
"""
import json
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402


def fit(columns, y):
    """Least squares y ~ a @ c with c >= 0 (a constant term included): a column whose
    coefficient comes out negative is dropped and the others refitted, until none is."""
    a = np.column_stack([np.ones(len(y))] + columns)
    active = list(range(a.shape[1]))
    c = np.zeros(a.shape[1])
    while active:
        sol, *_ = np.linalg.lstsq(a[:, active], y, rcond=None)
        if (sol >= 0).all():
            c[active] = sol
            break
        active.pop(int(np.argmin(sol)))
    return c, a


def main(argv):
    if len(argv) < 3:
        sys.exit("usage: plot_scaling.py POINTS.jsonl OUT.png [--fits FITS.json]")
    points = [json.loads(line) for line in open(argv[1]) if line.strip()]
    fits_out = argv[argv.index("--fits") + 1] if "--fits" in argv else None
    methods = sorted({p["method"].split("-")[0].rstrip("0123456789x") + "-" for p in points})
    family = lambda p: p["method"].split("-")[0].rstrip("0123456789x") + "-"  # noqa: E731
    colours = dict(zip(methods, ["tab:blue", "tab:orange", "tab:green", "tab:red"]))
    label = {"BSLMBRC-": "BSLMBRC", "radixk-": "radix-k (MBR+RLE)", "23swap-": "2-3 swap (MBR+RLE)"}

    by_n = [p for p in points if p["axis"] == "n"]
    # the screen axis: its own points plus the n = 64, 512^2 point of the n axis
    by_screen = [p for p in points if p["axis"] == "screen"] + [
        p for p in by_n if p["n"] == 64 and p["screen"] == 512]

    fig, axes = plt.subplots(2, 2, figsize=(11, 8.5))
    fits = {}
    for col, (pts, xkey, xlabel) in enumerate(
            [(by_n, "n", "processors n (512 x 512)"),
             (by_screen, "screen", "screen side (n = 64)")]):
        if not pts:
            continue
        pix = np.array([p["pixels_processed"] for p in pts], float)
        msg = np.array([p["messages"] for p in pts], float)
        n = np.array([p["n"] for p in pts], float)
        live = np.array([p["live_wall_s"] for p in pts])
        replay = np.array([p["replay_wall_s"] for p in pts])
        rss = np.array([p["live_peak_rss_mib"] for p in pts])
        c_live, a_live = fit([pix], live)
        c_rep, a_rep = fit([msg], replay)
        c_rss, a_rss = fit([n, pix], rss)
        fits[xkey] = {"live_wall_s": {"t0": c_live[0], "per_pixel": c_live[1]},
                      "replay_wall_s": {"t0": c_rep[0], "per_message": c_rep[1]},
                      "live_peak_rss_mib": {"r0": c_rss[0], "per_processor": c_rss[1],
                                            "per_pixel": c_rss[2]}}
        ax_t, ax_m = axes[0][col], axes[1][col]
        for m in methods:
            sel = sorted((i for i, p in enumerate(pts) if family(p) == m), key=lambda i: pts[i][xkey])
            if not sel:
                continue
            x = [pts[i][xkey] for i in sel]
            c = colours[m]
            ax_t.plot(x, live[sel], "o-", color=c, label=f"{label.get(m, m)} live")
            ax_t.plot(x, replay[sel], "s:", color=c, label=f"{label.get(m, m)} replay")
            ax_t.plot(x, a_live[sel] @ c_live, "--", color="grey", lw=0.8)
            ax_t.plot(x, a_rep[sel] @ c_rep, "-.", color="grey", lw=0.8)
            ax_m.plot(x, rss[sel], "o-", color=c, label=f"{label.get(m, m)} live")
            ax_m.plot(x, [pts[i]["replay_peak_rss_mib"] for i in sel], "s:", color=c,
                      label=f"{label.get(m, m)} replay")
            ax_m.plot(x, a_rss[sel] @ c_rss, "--", color="grey", lw=0.8)
        ax_t.plot([], [], "--", color="grey", lw=0.8, label="expected live: t0 + a x pixels")
        ax_t.plot([], [], "-.", color="grey", lw=0.8, label="expected replay: t0 + b x messages")
        ax_m.plot([], [], "--", color="grey", lw=0.8, label="expected: r0 + r1 n + r2 x pixels")
        for ax, ylabel in ((ax_t, "wall time of one frame (s)"), (ax_m, "peak RSS (MiB)")):
            ax.set_xscale("log", base=2)
            ax.set_yscale("log")
            ax.set_xlabel(xlabel)
            ax.set_ylabel(ylabel)
            ax.grid(True, which="both", alpha=0.3)
        ax_t.legend(fontsize=6.5)
        ax_m.legend(fontsize=6.5)
    fig.suptitle("sortlast: cost of one frame, live and replayed (bench/scaling.sh)")
    fig.tight_layout()
    fig.savefig(argv[2], dpi=110)
    if fits_out:
        with open(fits_out, "w") as f:
            json.dump(fits, f, indent=1)


if __name__ == "__main__":
    main(sys.argv)
