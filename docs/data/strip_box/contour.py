#!/usr/bin/python3
"""The contour region against the strip and the wall stress, seed by seed on the same trajectory.
usage: contour.py STRIP_DIR CONTOUR_DIR   (sN.h5 with vesicle.strip_region = strip, kN.h5 with = contour,
the same scene and seed N; only runs whose stdout, sN.txt and kN.txt, ends in its self-check count)
Per seed: each estimator's kept mean and quoted error, and contour - strip with its paired error; the
wall stress's series of the two runs must agree to the bit (the same trajectory). Then over the seeds:
means, scatter, rms quoted errors, the wall stress's over each, and contour - strip (scatter / sqrt n)."""
import os, sys, numpy as np
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "../../../tools"))
import mpcves_h5 as m
sdir, kdir = sys.argv[1], sys.argv[2]
def finished(path):
    t = path[:-3] + ".txt"
    return os.path.exists(t) and any(l.startswith("self-check") for l in open(t))
rows = []
for s in range(1, 100):
    a, b = os.path.join(sdir, "s%d.h5" % s), os.path.join(kdir, "k%d.h5" % s)
    if not (finished(a) and finished(b)):
        continue
    A, B = m.Run(a), m.Run(b)
    same = np.array_equal(A.series("eta_intrinsic").value, B.series("eta_intrinsic").value)
    sa, sb = A.series("eta_intrinsic_strip").kept_value(), B.series("eta_intrinsic_strip").kept_value()
    wa = A.series("eta_intrinsic").kept_value()
    w = A.min_window("eta_intrinsic_strip")
    q = [m.mean_error(A.error_values("eta_intrinsic_strip"), w)[0],
         m.mean_error(B.error_values("eta_intrinsic_strip"), w)[0],
         m.mean_error(A.error_values("eta_intrinsic"), A.min_window("eta_intrinsic"))[0]]
    d = sb - sa
    rows.append([sa.mean(), sb.mean(), wa.mean()] + q + [d.mean(), m.mean_error(d, w)[0]])
    print("seed %2d  strip %+.3f +- %.3f  contour %+.3f +- %.3f  wall %+.3f +- %.3f  contour - strip %+.3f +- %.3f%s"
          % (s, sa.mean(), q[0], sb.mean(), q[1], wa.mean(), q[2], d.mean(), rows[-1][-1],
             "" if same else "  NOT THE SAME TRAJECTORY"))
r = np.array(rows); n = len(r)
if n < 2:
    sys.exit("fewer than 2 finished pairs")
sc, rq = r[:, :3].std(0, ddof=1), np.sqrt((r[:, 3:6] ** 2).mean(0))
print("%d seeds             strip  contour   wall" % n)
print("  mean            %7.3f  %7.3f  %7.3f" % tuple(r[:, :3].mean(0)))
print("  seed scatter    %7.3f  %7.3f  %7.3f" % tuple(sc))
print("  quoted (rms)    %7.3f  %7.3f  %7.3f" % tuple(rq))
print("  wall / this: quoted %.2f %.2f, scatter %.2f %.2f (strip, contour)"
      % (rq[2] / rq[0], rq[2] / rq[1], sc[2] / sc[0], sc[2] / sc[1]))
print("  contour - strip %+.4f +- %.4f (scatter / sqrt n; rms of the pairs' quoted errors %.3f)"
      % (r[:, 6].mean(), r[:, 6].std(ddof=1) / np.sqrt(n), np.sqrt((r[:, 7] ** 2).mean())))
