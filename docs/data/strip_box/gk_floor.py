#!/usr/bin/python3
"""The Green-Kubo floor of each eta_I estimator against what the runs quote.
A fluid whose stress is local in space gives Var(mean over T of int w sigma_xy dA) = 2 eta kT int w^2 dA / T,
so sigma(eta_I) >= sqrt(2 eta_out kT <int w^2 dA> / T) / (eta_out gamma_dot S0), with w the region's weight
(the strip's or the box's, rebuilt from the stored bead positions) and w = 1 over the channel for the wall
stress. The collisions' mean virial (Rao-Blackwell) removes the draws' share, so a run may quote a little
below it; an estimator above it carries noise that its area does not explain.
usage: gk_floor.py STRIP_DIR BOX_DIR  (sN.h5 and cN.h5 of seed N, as seeds.py)"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m

def ramp_w(lo, hi, ramp, grid):  # 1 on [lo, hi], falling linearly to 0 over ramp on each side
    return np.clip(np.minimum(grid - (lo - ramp), (hi + ramp) - grid) / ramp, 0, 1)

def areas(r, h=0.05):
    """<int w^2 dA> of the strip and of the box (with its walls' bands of 1 cell) over the kept samples."""
    lx, ly = r.pnum("box", "cells_x"), r.pnum("box", "cells_y")
    mg, rp = r.pnum("vesicle", "strip_margin"), r.pnum("vesicle", "strip_ramp")
    ys = np.arange(h / 2, ly, h)
    band = np.maximum(ramp_w(-1, 1, rp, ys), ramp_w(ly - 1, ly + 1, rp, ys))
    g = r.f["particles/membrane/position"]
    step = g["step"][()]
    keep = step >= r.discard * step.max()
    a_strip, a_box = [], []
    for p in g["value"][np.flatnonzero(keep)]:
        x = p[:, 0] - np.round((p[:, 0] - p[0, 0]) / lx) * lx   # one image of the ring
        ix = x.max() - x.min() + 2 * mg + 2 * rp / 3                # int w_x^2 dx
        wy = np.maximum(ramp_w(p[:, 1].min() - mg, p[:, 1].max() + mg, rp, ys), band)
        a_strip.append(ix * ly); a_box.append(ix * (wy ** 2).sum() * h)
    return np.mean(a_strip), np.mean(a_box), lx * ly

def contour_area(r, rays=128):
    """<int w^2 dA> of the contour region: w = 1 out to the beads' set widened by the margin
    (along rays from their centroid), then the ramp, plus the box's walls' bands (vesicle.strip_region = contour)."""
    lx = r.pnum("box", "cells_x")
    mg, rp = r.pnum("vesicle", "strip_margin"), r.pnum("vesicle", "strip_ramp")
    th = 2 * np.pi * np.arange(rays) / rays
    g = r.f["particles/membrane/position"]
    step = g["step"][()]
    keep = step >= r.discard * step.max()
    a = []
    for p in g["value"][np.flatnonzero(keep)]:
        x = p[:, 0] - np.round((p[:, 0] - p[0, 0]) / lx) * lx
        dx, dy = x - x.mean(), p[:, 1] - p[:, 1].mean()
        along = np.outer(np.cos(th), dx) + np.outer(np.sin(th), dy)
        across = np.outer(-np.sin(th), dx) + np.outer(np.cos(th), dy)
        R = np.where(np.abs(across) < mg, along + np.sqrt(np.maximum(mg ** 2 - across ** 2, 0)), 0).max(1)
        ix = x.max() - x.min() + 2 * mg + 2 * rp / 3                # the bands' int w_x^2 dx
        a.append(np.mean(R ** 2 / 2 + R * rp / 3 + rp ** 2 / 12) * 2 * np.pi + 2 * ix * (1 + rp / 3))
    return np.mean(a)

if __name__ == "__main__":
    sdir, bdir = sys.argv[1], sys.argv[2]
    seeds = [s for s in range(1, 100) if os.path.exists(os.path.join(sdir, "s%d.h5" % s))
             and os.path.exists(os.path.join(bdir, "c%d.h5" % s))]
    rows = []
    for s in seeds:
        a = m.Run(os.path.join(sdir, "s%d.h5" % s)); b = m.Run(os.path.join(bdir, "c%d.h5" % s))
        eta, kT = a.pnum("derived", "eta_out"), a.pnum("solvent", "kT")
        unit = eta * a.pnum("derived", "gamma_dot") * a.pnum("derived", "s0")
        t = a.series("eta_intrinsic").time; kept = a.series("eta_intrinsic").kept
        T = t[kept][-1] - t[kept][0] + (t[1] - t[0])                  # the kept windows' span
        floor = [np.sqrt(2 * eta * kT * A / T) / unit for A in areas(a)]
        w = a.min_window("eta_intrinsic_strip")
        q = [m.mean_error(a.error_values("eta_intrinsic_strip"), w)[0],
             m.mean_error(b.error_values("eta_intrinsic_strip"), w)[0],
             m.mean_error(a.error_values("eta_intrinsic"), a.min_window("eta_intrinsic"))[0]]
        rows.append(floor + q)
        print("seed %2d  floor strip %.3f box %.3f wall %.3f   quoted %.3f %.3f %.3f" % tuple([s] + floor + q))
    r = np.array(rows)
    rms = lambda k: np.sqrt(np.mean(r[:, k] ** 2))
    print("%d seeds, rms            floor    quoted   quoted/floor" % len(seeds))
    for k, name in enumerate(("strip", "box", "wall stress")):
        print("  %-12s          %6.3f   %6.3f   %6.2f" % (name, rms(k), rms(k + 3), rms(k + 3) / rms(k)))
    print("wall / strip: floor %.2f, quoted %.2f;  wall / box: floor %.2f, quoted %.2f"
          % (rms(2) / rms(0), rms(5) / rms(3), rms(2) / rms(1), rms(5) / rms(4)))
