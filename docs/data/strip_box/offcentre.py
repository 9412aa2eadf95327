#!/usr/bin/python3
"""Box minus strip against the vesicle's distance from the centre line, per sample window, over
pairs of runs on one trajectory each (same scene and seed; docs/stresslet.md).
usage: offcentre.py LY STRIP_DIR BOX_DIR  (sN.h5 in the first, cN.h5 in the second)"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
ly, sdir, bdir = float(sys.argv[1]), sys.argv[2], sys.argv[3]
seeds = [s for s in range(1, 100) if os.path.exists(os.path.join(sdir, "s%d.h5" % s))
         and os.path.exists(os.path.join(bdir, "c%d.h5" % s))]
D, Y, rows = [], [], []
for s in seeds:
    a = m.Run(os.path.join(sdir, "s%d.h5" % s)); b = m.Run(os.path.join(bdir, "c%d.h5" % s))
    d = b.series("eta_intrinsic_strip").kept_value() - a.series("eta_intrinsic_strip").kept_value()
    y = np.abs(a.series("center_of_mass").kept_value()[:, 1] - 0.5 * ly)
    w = a.min_window("eta_intrinsic_strip")
    rows.append((s, d.mean(), m.mean_error(d, w)[0], y.mean()))
    D += list(d); Y += list(y)
print("seed  box - strip        <|y_cm - L_y/2|> (cells)")
for s, dm, de, ym in rows:
    print("%4d  %+.3f +- %.3f    %.2f" % (s, dm, de, ym))
r = np.array(rows)
print("over the seeds: corr(box - strip, <|dy|>) = %.2f" % np.corrcoef(r[:, 1], r[:, 3])[0, 1])
D, Y = np.array(D), np.array(Y)
print("windows by |dy| (errors: window scatter / sqrt n, the windows taken as independent):")
for lo, hi in [(0, 1), (1, 2), (2, 3), (3, 99)]:
    k = (Y >= lo) & (Y < hi)
    if k.sum() > 1:
        print("  |dy| in [%g, %g): %4d windows, box - strip %+.3f +- %.3f" % (lo, hi, k.sum(), D[k].mean(), D[k].std(ddof=1) / np.sqrt(k.sum())))
c = np.polyfit(Y, D, 1)
print("fit: box - strip = %+.3f %+.3f |dy|" % (c[1], c[0]))
