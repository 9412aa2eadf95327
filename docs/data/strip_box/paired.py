#!/usr/bin/python3
"""Per part of strip_stress, the difference of two runs on one trajectory (same scene and seed,
another region) in eta_I units, with its error. usage: paired.py A.h5 B.h5 [A2.h5 B2.h5 ...]"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
names = "kinetic broken coll1 coll2 events membrane viscous".split()
D = []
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
