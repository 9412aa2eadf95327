#!/usr/bin/python3
"""How much of a complete estimator's noise the membrane's own stress carries, from the seeds' scatter.
Each run's mean of eta_I (strip or box, strip_stress summed) is split into the membrane's part (strip_stress
column 'membrane': its virial and bead kinetic term, also the stresslet's at lambda 1) and the rest (the
solvent's parts in the region, with the viscous term). Their seed-to-seed variances and covariance, pooled
over the sets (each about its own mean: the sets differ in start and eta_out), set the floor: every complete
estimator, the wall stress included, holds the membrane's part, so no region can quote less than its scatter.
It also prints the mean int w^2 dA of the strip, the box and the contour region (gk_floor.py).
usage: membrane_floor.py SET [SET ...]   (SET: a quoted glob of a set's runs, e.g. 'strip/s*.h5')"""
import glob, os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
from gk_floor import areas, contour_area
MEMBRANE = "kinetic broken coll1 coll2 events membrane viscous".split().index("membrane")
sets, area = [], []
for pattern in sys.argv[1:]:
    rows = []
    for f in sorted(glob.glob(pattern)):
        if f.endswith(".ckpt.h5"):
            continue
        r = m.Run(f)
        p = r.series("strip_stress").kept_value()
        unit = p.sum(1).mean() / r.series("eta_intrinsic_strip").kept_value().mean()  # stress per eta_I
        mem = p[:, MEMBRANE].mean() / unit
        total = r.series("eta_intrinsic_strip").kept_value().mean()
        rows.append((mem, total - mem, total, r.series("eta_intrinsic").kept_value().mean()))
        area.append(areas(r)[:2] + (contour_area(r),))
    sets.append(np.array(rows))
    print("%-40s %2d runs" % (pattern, len(rows)))
print("<int w^2 dA> over the runs' kept shapes: strip %.0f, box %.0f, the contour (vesicle.strip_region = contour) %.0f cells^2"
      % tuple(np.mean(area, axis=0)))
dev = np.vstack([s - s.mean(0) for s in sets])
dof = sum(len(s) - 1 for s in sets)
C = dev.T @ dev / dof
sd = np.sqrt(np.diag(C))
print("seed scatter over %d runs (%d dof), eta_I units: membrane %.3f, the rest %.3f, their sum %.3f, wall stress %.3f"
      % (len(dev), dof, *sd))
print("  var(sum) = var(membrane) %.4f + var(rest) %.4f + 2 cov %.4f  (membrane-rest correlation %.2f)"
      % (C[0, 0], C[1, 1], 2 * C[0, 1], C[0, 1] / (sd[0] * sd[1])))
print("  wall over: the sum %.2f, the membrane alone %.2f  (the precision gain of this region, and of a region"
      " holding nothing but the membrane)" % (sd[3] / sd[2], sd[3] / sd[0]))
