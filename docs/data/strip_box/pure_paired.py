#!/usr/bin/python3
"""purebox strip (S) and box (B) on one trajectory: box - strip per window, and over the box's extra
strain (the y-ramps' velocity term): c = diff / (eta * (visc_B - visc_S)). usage: pure_paired.py S.txt B.txt W (W: the width the box prints)
S.txt, B.txt: purebox 0 and purebox 1 with the same arguments (one trajectory: the same seed)"""
import sys, numpy as np
S = np.loadtxt(sys.argv[1]); B = np.loadtxt(sys.argv[2]); W = float(sys.argv[3]); vw = 0.339401
n = min(len(S), len(B)); S = S[:n]; B = B[:n]
assert np.allclose(S[:, 1], B[:, 1])        # the same trajectory: the same wall stress
eta = S[:, 1].mean()
vs = S[:, 3]; vb = B[:, 3] - 2 * vw * W   # the box's wall term added here (see purebox.c)
ds = S[:, 2] + eta * vs; db = B[:, 2] + eta * vb
d = db - ds; x = eta * (vb - vs)
def err(a, blk=10):
    m = len(a) // blk * blk; b = a[:m].reshape(-1, blk).mean(1); return b.std(ddof=1) / np.sqrt(len(b))
print("windows %d, eta %.3f; strip dS %.3f +- %.3f, box dS %.3f +- %.3f" % (n, eta, ds.mean(), err(ds), db.mean(), err(db)))
print("box - strip %.4f +- %.4f; extra strain term %.3f +- %.3f; c = %.4f +- %.4f" % (
    d.mean(), err(d), x.mean(), err(x), d.mean() / x.mean(), err(d) / x.mean()))
