#!/usr/bin/python3
"""Strip, box and wall stress over seeds, each run's kept mean, and the differences of the two
regional estimators from the wall stress (which leaves nothing out) on the same trajectory.
usage: wall_decides.py STRIP_DIR BOX_DIR LY [REF.h5]  (sN.h5 and cN.h5 of seed N, differing only
in vesicle.strip_region, with their stdout in sN.txt and cN.txt: only finished pairs count; BOX_DIR
"-": the strip alone)
REF.h5, a better reference of the same channel, replaces the eta_out that the runs read: the wall's
eta_I = (eta/eta_out - 1)/phi is recomputed from its window eta; a regional estimator is
(T + eta_out Q)/(eta_out gamma_dot S0), T its parts but the viscous one (observables/strip_stress),
so only T/(eta_out gamma_dot S0) scales with the ratio of the two eta_out (the run's shear rate is
its own). Its bulk slope is left as the runs read it."""
import os, sys, h5py, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
sdir, bdir, ly = sys.argv[1], sys.argv[2], float(sys.argv[3])
def finished(d, name):  # the run's stdout (NAME.txt beside NAME.h5) ends in its self-check
    t = os.path.join(d, name + ".txt")
    return os.path.exists(t) and any(l.startswith("self-check") for l in open(t))
box = bdir != "-"
seeds = [s for s in range(1, 100) if finished(sdir, "s%d" % s) and (not box or finished(bdir, "c%d" % s))]
new_eta_out = None
if len(sys.argv) > 4:
    with h5py.File(sys.argv[4], "r") as f:
        new_eta_out, err = float(f.attrs["eta_out"]), float(f.attrs["eta_out_error"])
    print("eta_out from %s: %.5g +- %.2g (%.3f %%)" % (sys.argv[4], new_eta_out, err, 100 * err / new_eta_out))
def not_viscous(run):  # the kept mean of T / (eta_out gamma_dot S0): all parts but the viscous one
    parts = run.series("strip_stress").kept_value().mean(axis=0)
    unit = run.pnum("derived", "eta_out") * run.pnum("derived", "gamma_dot") * run.pnum("derived", "s0")
    return parts[:-1].sum() / unit
r = []
for s in seeds:
    a = m.Run(os.path.join(sdir, "s%d.h5" % s)); b = m.Run(os.path.join(bdir, "c%d.h5" % s)) if box else a
    st = a.series("eta_intrinsic_strip").kept_value().mean()
    bx = b.series("eta_intrinsic_strip").kept_value().mean() if box else np.nan
    w = a.series("eta_intrinsic").kept_value().mean()
    if new_eta_out is not None:
        old, phi = a.pnum("derived", "eta_out"), a.pnum("derived", "phi")
        assert abs(b.pnum("derived", "eta_out") - old) < 1e-9 * old, "the pair read different references"
        w = ((1 + phi * w) * old / new_eta_out - 1) / phi
        st, bx = [e + not_viscous(run) * (old / new_eta_out - 1) for e, run in ((st, a), (bx, b))]
    dy = np.abs(a.series("center_of_mass").kept_value()[:, 1] - 0.5 * ly).mean()
    r.append((s, st, bx, w, dy))
    print("seed %2d  strip %+.3f  %swall %+.3f  <|y_cm - L_y/2|> %.2f"
          % (s, st, "box %+.3f  " % bx if box else "", w, dy))
r = np.array(r); n = len(r)
sem = lambda x: x.std(ddof=1) / np.sqrt(len(x))
print("%d seeds (errors: scatter / sqrt N)" % n)
for k, name in ((1, "strip"), (2, "box"), (3, "wall stress"))[::2 if not box else 1]:
    print("  %-12s %.3f +- %.3f" % (name, r[:, k].mean(), sem(r[:, k])))
for k, name in ((1, "strip - wall"), (2, "box - wall"))[:2 if box else 1]:
    d = r[:, k] - r[:, 3]
    print("  %-12s %+.3f +- %.3f" % (name, d.mean(), sem(d)))
d = r[:, 2] - r[:, 1]
print("  %smean distance from the centre line %.2f cells"
      % ("box - strip  %+.3f +- %.3f; " % (d.mean(), sem(d)) if box else "", r[:, 4].mean()))
