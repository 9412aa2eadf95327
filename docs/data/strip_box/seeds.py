#!/usr/bin/python3
"""The box against the strip and the wall stress over seeds of one scene (docs/stresslet.md).
usage: seeds.py STRIP_DIR BOX_DIR  (sN.h5 in the first, cN.h5 in the second: runs of seed N that
differ only in vesicle.strip_region, so the same trajectory)"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
rows = []
sdir, bdir = sys.argv[1], sys.argv[2]
seeds = [s for s in range(1, 100) if os.path.exists(os.path.join(sdir, "s%d.h5" % s))
         and os.path.exists(os.path.join(bdir, "c%d.h5" % s))]
for s in seeds:
    a = m.Run(os.path.join(sdir, "s%d.h5" % s)); b = m.Run(os.path.join(bdir, "c%d.h5" % s))
    w = a.min_window("eta_intrinsic_strip")
    ea = a.series("eta_intrinsic_strip").kept_value(); eb = b.series("eta_intrinsic_strip").kept_value()
    ew = a.series("eta_intrinsic").kept_value()
    qa = m.mean_error(a.error_values("eta_intrinsic_strip"), w)[0]
    qb = m.mean_error(b.error_values("eta_intrinsic_strip"), w)[0]
    qw = m.mean_error(a.error_values("eta_intrinsic"), a.min_window("eta_intrinsic"))[0]
    rows.append((ea.mean(), eb.mean(), ew.mean(), qa, qb, qw))
r = np.array(rows)
n = len(r)
names = ["strip", "box", "wall stress"]
print("%d seeds of the paper case" % len(seeds) + "  (100 k steps, 7.84 tau_c after the discard)")
print("%-12s %8s %8s %8s %8s" % ("estimator", "mean", "scatter", "quoted", "ratio"))
for k in range(3):
    sc = r[:, k].std(ddof=1); q = np.sqrt(np.mean(r[:, 3 + k] ** 2))
    print("%-12s %8.3f %8.3f %8.3f %8.2f" % (names[k], r[:, k].mean(), sc, q, sc / q))
d = r[:, 1] - r[:, 0]
print("box - strip: %.3f +- %.3f (scatter / sqrt N)" % (d.mean(), d.std(ddof=1) / np.sqrt(n)))
qs, qb, qw = [np.sqrt(np.mean(r[:, k] ** 2)) for k in (3, 4, 5)]
print("quoted wall / strip %.2f, wall / box %.2f" % (qw / qs, qw / qb))
sw, ss, sb = r[:, 2].std(ddof=1), r[:, 0].std(ddof=1), r[:, 1].std(ddof=1)
print("by the scatter: wall / strip %.2f, wall / box %.2f" % (sw / ss, sw / sb))
