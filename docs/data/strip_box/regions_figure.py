#!/usr/bin/python3
"""Draws the three regions of vesicle.strip_region (strip, box, contour) around one stored shape of a run:
the weight w on a grid, as stressstrip.h builds it (margin and ramp from the run's parameters).
usage: regions_figure.py RUN.h5 OUT.png [FRAME]   (FRAME: index of the stored shape, default the last)"""
import os, sys, numpy as np
import matplotlib; matplotlib.use("Agg")
import matplotlib.pyplot as plt
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
r = m.Run(sys.argv[1])
lx, ly = r.pnum("box", "cells_x"), r.pnum("box", "cells_y")
mg, rp, band = r.pnum("vesicle", "strip_margin"), r.pnum("vesicle", "strip_ramp"), 1.0
p = r.f["particles/membrane/position/value"][int(sys.argv[3]) if len(sys.argv) > 3 else -1]
x = p[:, 0] - np.round((p[:, 0] - p[0, 0]) / lx) * lx; y = p[:, 1]
def ramp(d, lo, hi):  # 1 on [lo, hi], linear to 0 over rp on each side
    return np.clip(np.minimum(d - (lo - rp), (hi + rp) - d) / rp, 0, 1)
X, Y = np.meshgrid(np.linspace(x.min() - 12, x.max() + 12, 500), np.linspace(0, ly, 400))
wx = ramp(X, x.min() - mg, x.max() + mg)
bands = np.maximum(ramp(Y, -1e9, band), ramp(Y, ly - band, 1e9))
y0, y1 = y.min() - mg, y.max() + mg
strip = wx
box = wx * np.maximum(ramp(Y, y0, y1), bands)
# the contour: along 128 rays from the centroid, the farthest point of the disks of radius mg about the beads
ox, oy = x.mean(), y.mean(); th = 2 * np.pi * np.arange(128) / 128
along = np.outer(np.cos(th), x - ox) + np.outer(np.sin(th), y - oy)
across = np.outer(-np.sin(th), x - ox) + np.outer(np.cos(th), y - oy)
reach = np.where(np.abs(across) < mg, along + np.sqrt(np.maximum(mg ** 2 - across ** 2, 0)), 0).max(1)
t = np.mod(np.arctan2(Y - oy, X - ox), 2 * np.pi) * 128 / (2 * np.pi)
j = np.floor(t).astype(int) % 128; f = t - np.floor(t)
R = reach[j] + f * (reach[(j + 1) % 128] - reach[j])
wc = np.clip(1 - (np.hypot(X - ox, Y - oy) - R) / rp, 0, 1)
zone = (Y >= y0 - rp - 0.5) & (Y <= y1 + rp + 0.5)
contour = np.where(zone, wc, wx * bands)
fig, ax = plt.subplots(1, 3, figsize=(12, 4.2), sharey=True)
for a, w, name in zip(ax, (strip, box, contour), ("strip (the default)", "box", "contour")):
    im = a.pcolormesh(X, Y, w, cmap="Blues", vmin=0, vmax=1, shading="auto")
    a.plot(np.append(x, x[0]), np.append(y, y[0]), "r-", lw=1)
    a.set_title("vesicle.strip_region = %s" % name, fontsize=10); a.set_aspect("equal"); a.set_xlabel("x [cells]")
ax[0].set_ylabel("y [cells] (walls at 0 and %g)" % ly)
fig.colorbar(im, ax=ax, shrink=0.8, label="weight w")
fig.savefig(sys.argv[2], dpi=110, bbox_inches="tight")
print("wrote", sys.argv[2])
