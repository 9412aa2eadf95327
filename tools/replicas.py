#!/usr/bin/python3
"""Check a run's error bars against its replicas: runs of one scene that differ only in the seed.

For each observable mean (the three eta_I estimators, Theta, A, y_cm, the bead temperature and the
wall-stress viscosity): the mean over the replicas, the scatter of the replicas' means (their
standard deviation), the rms of the errors the runs quote (the error model of src/stats.c, over
the samples after each file's discard fraction), and their ratio. A ratio near 1 says the quoted
errors are right; with N replicas the scatter itself is uncertain by about 1/sqrt(2 (N - 1)) (27 %
for 8), so ratios within 0.7-1.4 are consistent with 1 at N = 8. Also the mean of tau_int and of
the independent samples, and how many runs call the mean too short for an error bar. The error of
the replicas' common mean is the scatter over sqrt(N) (as tools/sweep.py combines replicas).

example:  tools/replicas.py seeds/s*.h5
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402

# (label, observable, column)
QUANTITIES = [
    ("eta_I strip", "eta_intrinsic_strip", None),
    ("eta_I wall stress", "eta_intrinsic", None),
    ("eta_I stresslet", "eta_intrinsic_stresslet", None),
    ("<Theta>", "inclination", None),
    ("<A>", "asphericity", None),
    ("<y_cm>", "center_of_mass", 1),
    ("bead kT", "membrane_temperature", None),
    ("eta", "viscosity", None),
]


def main():
    p = m.parser(__doc__, multi=True)
    args = p.parse_args()
    if len(args.files) < 2:
        sys.exit("replicas.py: give at least two replicas (runs of one scene, other seeds)")
    runs = [m.Run(f, args.discard) for f in args.files]
    print("%d replicas: %s" % (len(runs), ", ".join(os.path.basename(f) for f in args.files)))
    hdr = "%-18s %12s %11s %11s %7s %9s %8s %6s %13s" % (
        "observable", "mean of N", "scatter", "quoted rms", "ratio", "tau_int", "indep.",
        "short", "N-mean error")
    print(hdr)
    print("-" * len(hdr))
    for label, name, col in QUANTITIES:
        if not all(r.has(name) for r in runs):
            continue
        means, errs, taus, indep, short = [], [], [], [], 0
        for r in runs:
            v = r.series(name, col).kept_value()
            v = v[np.isfinite(v)]
            e = r.error_values(name, col)
            err, tau, ind, too_short = m.mean_error(e[np.isfinite(e)], r.min_window(name))
            means.append(v.mean() if len(v) else np.nan)
            errs.append(err)
            taus.append(tau)
            indep.append(ind)
            short += bool(too_short)
        means, errs = np.array(means), np.array(errs)
        scatter = means.std(ddof=1)
        quoted = np.sqrt(np.nanmean(errs ** 2))
        print("%-18s %12.5g %11.3g %11.3g %7.2f %9.3g %8.0f %3d/%-2d %13.3g" % (
            label, means.mean(), scatter, quoted, scatter / quoted if quoted > 0 else np.nan,
            np.nanmean(taus), np.nanmean(indep), short, len(runs), scatter / np.sqrt(len(runs))))
    print("(ratio = scatter / quoted rms; its own uncertainty is about %.0f %% for %d replicas)"
          % (100 / np.sqrt(2 * (len(runs) - 1)), len(runs)))


if __name__ == "__main__":
    main()
