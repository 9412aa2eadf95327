#!/usr/bin/python3
"""Per part of strip_stress, the difference of two runs on one trajectory (same scene and seed,
another region) in eta_I units, with its error; the share of kept samples on which the two differ
(a box that fell back to the strip wall to wall equals it there); and the sum over the viscous part
(for a box against a strip: the residual per unit of the bulk bands' strain). With several pairs,
their mean and its error from the pairs' scatter.
usage: paired.py A.h5 B.h5 [A2.h5 B2.h5 ...]"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
names = "kinetic broken coll1 coll2 events membrane viscous".split()
rows = []
for a_, b_ in zip(sys.argv[1::2], sys.argv[2::2]):
    a = m.Run(a_); b = m.Run(b_)
    pa = a.series("strip_stress").kept_value(); pb = b.series("strip_stress").kept_value()
    scale = a.series("strip_stress").kept_value().sum(1).mean() / a.series("eta_intrinsic_strip").kept_value().mean()
    d = (pb - pa) / scale
    w = a.min_window("eta_intrinsic_strip")
    print(b_, "minus", a_, "per part (eta_I units):")
    for k, n in enumerate(names):
        print("   %-9s %8.3f +- %.3f" % (n, d[:, k].mean(), m.mean_error(d[:, k], w)[0]))
    t = d.sum(1)
    print("   %-9s %8.3f +- %.3f" % ("sum", t.mean(), m.mean_error(t, w)[0]))
    active = np.mean(t != 0)
    v = d[:, names.index("viscous")].mean()
    print("   differ on %.3f of the kept samples; sum / viscous %s" % (active, "%.4f" % (t.mean() / v) if v else "-"))
    rows.append((t.mean(), v, active))
if len(rows) > 1:
    r = np.array(rows); n = len(r)
    print("mean of %d pairs: sum %.4f +- %.4f (scatter / sqrt %d), viscous %.3f, differ on %.3f; "
          "sum / viscous %.4f +- %.4f" % (n, r[:, 0].mean(), r[:, 0].std(ddof=1) / np.sqrt(n), n, r[:, 1].mean(),
                                           r[:, 2].mean(), r[:, 0].sum() / r[:, 1].sum(),
                                           r[:, 0].std(ddof=1) / np.sqrt(n) / abs(r[:, 1].mean())))
