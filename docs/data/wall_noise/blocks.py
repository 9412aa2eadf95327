#!/usr/bin/python3
"""Block variances of the wall-stress viscosity's windows with the momentum moment's change taken out
(the channel's internal stress, the series whose error the summary quotes), pooled over runs of one
scene: for a series without long-time correlations, b x Var(mean of b windows) stays at its b = 1
value, and a fall at large b is noise that the error model does not see. Each run's kept windows are
used, about the runs' common mean (the scene's; not each run's own, which would bias long blocks;
with one run, its own).
usage: blocks.py RUN.h5 [RUN.h5 ...]"""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m

def wh(p, k):  # Wilson-Hilferty quantile of chi^2_k / k for the standard-normal quantile p
    return (1 - 2 / (9 * k) + p * np.sqrt(2 / (9 * k))) ** 3

runs = [np.asarray(m.Run(p).error_values("viscosity"), float) for p in sys.argv[1:]]
n = min(len(r) for r in runs)
S = np.array([r[-n:] for r in runs])
mu = S.mean()
v1 = ((S - mu) ** 2).mean()
print("%d runs x %d windows, mean eta %.4f; b x Var(block mean) against b = 1 (%.4g)" % (len(S), n, mu, v1))
print("   b  blocks  b*Var/Var_1   95 % range for white noise")
b = 1
while b <= n:
    nb = n // b
    B = S[:, :nb * b].reshape(len(S), nb, b).mean(axis=2)
    k = B.size
    r = ((B - mu) ** 2).mean() * b / v1
    print("%4d  %6d  %10.3f     [%.2f, %.2f]" % (b, k, r, wh(-1.96, k), wh(1.96, k)))
    b *= 2
if len(S) > 1:
    print("sd of the runs' means %.4f; white noise from b = 1 would give %.4f" % (S.mean(axis=1).std(ddof=1), np.sqrt(v1 / n)))
