#!/usr/bin/python3
"""sigma_cm of long runs against the discarded leading fraction: about the kept part's mean and
about the centre line L_y/2, with <y_cm> - L_y/2 and the time the centre of mass first comes
within 1 cell of L_y/2 (1 tau_c running mean). With --plot PNG, also y_cm(t) of each run (1 tau_c
means). usage: sigma_cm_discard.py [--plot PNG] OUT.h5 [OUT.h5 ...]"""
import os, sys, numpy as np
here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../../tools"))
import mpcves_h5 as m
from sweep import rms_err

args = sys.argv[1:]
plot = None
if args[:1] == ["--plot"]:
    plot, args = args[1], args[2:]
curves = []
for path in args:
    with m.Run(path) as run:
        R0 = run.pnum("vesicle", "radius")
        half = 0.5 * run.pnum("box", "cells_y")
        s = run.series("center_of_mass", 1)
        t = s.time / run.tau_c
        y = s.value
        w = max(1, int(round(len(t) / max(t[-1] - t[0], 1e-9))))  # samples per tau_c
        smooth = np.convolve(y, np.ones(w) / w, mode="valid")
        near = np.nonzero(np.abs(smooth - half) < 1.0)[0]
        arrive = t[near[0] + w // 2] if len(near) else float("nan")
        print("%s: kappa/(kT R0) = %s, %.1f tau_c written, y0 - L_y/2 = %+.1f, within 1 cell of "
              "L_y/2 after %.1f tau_c" % (path, run.param("vesicle", "bending"), t[-1],
                                           y[0] - half, arrive))
        k1 = np.floor(t - t[0]).astype(int)
        cnt = np.bincount(k1)
        curves.append((run.param("vesicle", "bending"), np.arange(len(cnt))[cnt > 0] + 0.5,
                       (np.bincount(k1, weights=y)[cnt > 0] / cnt[cnt > 0] - half) / R0, arrive))
        print("  discard  kept tau_c  <y_cm>-L_y/2   sigma_cm/R0 (mean)   (centre)")
        for f in (0.2, 0.3, 0.4, 0.5, 0.6):
            k = t >= f * t[-1]
            a, ea = rms_err(y[k])
            c, ec = rms_err(y[k], half)
            print("  %5.1f   %8.1f   %+8.2f      %.3f +- %.3f     %.3f +- %.3f"
                  % (f, t[-1] - f * t[-1], y[k].mean() - half, a / R0, ea / R0, c / R0, ec / R0))

if plot:
    m.setup_matplotlib()
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(9, 3.6))
    for kappa, tc, yc, arrive in curves:
        line, = ax.plot(tc, yc, label=r"$\kappa/(k_BTR_0)$ = %s" % kappa)
        if np.isfinite(arrive):
            ax.axvline(arrive, color=line.get_color(), ls=":", lw=1)
    ax.axhline(0, color="k", lw=0.8)
    ax.set_xlabel(r"$t/\tau_c$")
    ax.set_ylabel(r"$(y_{cm} - L_y/2)/R_0$")
    ax.set_title("long runs from $y_0 = L_y/2 - 8$: 1 $\\tau_c$ means (dotted: first within a cell of $L_y/2$)",
                 fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(plot, dpi=110)
    print("wrote", plot)
