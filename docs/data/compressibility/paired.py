#!/usr/bin/python3
"""Paired strip settings on one trajectory, after the warm-up (step > 150000): means and block
errors of the wall stress's and the strip's eta_I, their differences from the first run, and the
momentum moment at the span's ends.  usage: paired.py R0 R70 [...]  (RUN.h5 of runs continued from one
checkpoint at step 150000 with other strip settings: docs/stresslet.md)"""
import sys, h5py, numpy as np
def load(name):
    f = h5py.File(name + ".h5", "r")
    o = f["observables"]
    def get(k):
        s = o[k]["step"][:]; v = o[k]["value"][:]
        m = s > 150000
        return s[m], v[m]
    return get
def blocks(x, nb=8):
    n = len(x) // nb * nb
    b = x[:n].reshape(nb, -1).mean(axis=1)
    return x.mean(), b.std(ddof=1) / np.sqrt(nb)
names = sys.argv[1:]
data = {}
for n in names:
    g = load(n)
    s, wall = g("eta_intrinsic"); _, strip = g("eta_intrinsic_strip"); _, parts = g("strip_stress")
    _, M = g("momentum_moment")
    data[n] = (s, wall, strip, parts, M)
s0, wall0, strip0, parts0, M0 = data[names[0]]
print("windows %d, steps %d-%d" % (len(s0), s0[0], s0[-1]))
for nb in (8, 16):
    print("-- %d blocks" % nb)
    m, e = blocks(wall0, nb); print("wall              %7.3f +- %.3f" % (m, e))
    for n in names:
        s, wall, strip, parts, M = data[n]
        assert np.array_equal(s, s0) and np.allclose(wall, wall0), n
        m, e = blocks(strip, nb); d, de = blocks(strip - strip0, nb); w, we = blocks(strip - wall0, nb)
        print("%-5s strip %7.3f +- %.3f   - %s %+7.3f +- %.3f   - wall %+7.3f +- %.3f" % (n, m, e, names[0], d, de, w, we))
s, wall, strip, parts, M = data[names[0]]
print("momentum moment M at the span's ends: %.1f %.1f (change %.1f)" % (M[0], M[-1], M[-1] - M[0]))
print("parts of %s (means):" % names[0], np.round(parts.mean(axis=0), 3))
for n in names[1:]:
    print("parts of %s - %s:" % (n, names[0]), np.round((data[n][3] - parts).mean(axis=0), 3))
