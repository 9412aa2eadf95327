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

The runs must be replicas: each file's parameters (parameters/<section>, the scene with its
overrides as the run resolved them) equal to the first file's, with or without a vesicle alike,
but for run.seed, which must differ, and the keys that do not change the physics: run.steps,
run.output, run.checkpoint, run.checkpoint_every, run.max_hours, run.min_steps,
run.target_error, run.progress_interval, run.fields_every, run.profile_every, and the derived
particle count and ranks; run.discard too when --discard is given.  Otherwise it stops with one
line naming the first key that differs and the two files (a file given twice, likewise).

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


# parameters that may differ between replicas: the seed (checked apart), the run's length and
# files, and what only its bookkeeping or output depends on
FREE = {("run", k) for k in ("seed", "steps", "output", "checkpoint", "checkpoint_every",
                             "max_hours", "min_steps", "target_error", "progress_interval",
                             "fields_every", "profile_every")} | \
       {("derived", "particles"), ("derived", "ranks")}  # the initial fill draws on the seed
SECTIONS = ("box", "solvent", "walls", "vesicle", "run", "derived")  # the order they are checked


def parameters(run):
    """{(section, key): value} of parameters/<section> (every group under parameters/)."""
    out = {}
    g = run.f["parameters"]
    names = [s for s in SECTIONS if s in g] + sorted(s for s in g if s not in SECTIONS)
    for sec in names:
        if isinstance(g[sec], m.h5py.Group):
            for key in sorted(g[sec].attrs):
                v = m._decode(g[sec].attrs[key])
                out[(sec, key)] = v.tolist() if isinstance(v, m.np.ndarray) else v
    return out


def shown(v):
    return "%.10g" % v if isinstance(v, float) else str(v).lower() if isinstance(v, bool) else \
        "'%s'" % v if isinstance(v, str) and v != "(absent)" else str(v)


def same(a, b):
    if isinstance(a, float) and isinstance(b, float) and a != a and b != b:
        return True  # NaN in both
    return type(a) is type(b) and a == b or (isinstance(a, (int, float)) and
                                              isinstance(b, (int, float)) and a == b)


def check_replicas(runs, free):
    """Stop with one line unless the runs are distinct files of one scene with distinct seeds."""
    seen = {}
    for r in runs:
        try:
            st = os.stat(r.path)
            ident = (st.st_dev, st.st_ino)
        except OSError:
            ident = os.path.realpath(r.path)
        if ident in seen:
            sys.exit("replicas.py: %s and %s are the same file; give each replica once"
                     % (seen[ident], r.path))
        seen[ident] = r.path
    first, ref = runs[0], parameters(runs[0])
    for r in runs[1:]:
        if r.has_vesicle != first.has_vesicle:
            sys.exit("replicas.py: %s and %s are not replicas: %s has a vesicle, %s has none"
                     % (first.path, r.path, *((first.path, r.path) if first.has_vesicle
                                              else (r.path, first.path))))
        par = parameters(r)
        for key in list(ref) + [k for k in par if k not in ref]:
            if key in free:
                continue
            a, b = ref.get(key, "(absent)"), par.get(key, "(absent)")
            if not same(a, b):
                sys.exit("replicas.py: %s and %s are not replicas: %s.%s is %s in %s, %s in %s "
                         "(replicas differ only in run.seed%s)"
                         % (first.path, r.path, key[0], key[1], shown(a), first.path, shown(b),
                            r.path,
                            "; give --discard F to use one fraction for all"
                            if key == ("run", "discard") else ""))
    seeds = {}
    for r in runs:
        seed = r.param("run", "seed", None)
        if seed in seeds:
            sys.exit("replicas.py: %s and %s have the same run.seed %s: not independent replicas "
                     "(run each with its own --set run.seed=N)" % (seeds[seed], r.path, seed))
        seeds[seed] = r.path


def main():
    p = m.parser(__doc__, multi=True)
    args = p.parse_args()
    if len(args.files) < 2:
        sys.exit("replicas.py: give at least two replicas (runs of one scene, other seeds)")
    runs = [m.Run(f, args.discard) for f in args.files]
    free = FREE | ({("run", "discard")} if args.discard is not None else set())
    check_replicas(runs, free)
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
    m.guarded(main)
