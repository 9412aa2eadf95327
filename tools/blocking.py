#!/usr/bin/python3
"""Block-averaging analysis (Flyvbjerg & Petersen) of mpcves time series.

For each observable, over the samples after the discard fraction: the mean, the standard error of
the mean at every blocking level k (blocks of 2^k samples, as long as there are at least 2 blocks,
with the uncertainty of that error, e/sqrt(2(n_b-1))), as a check of the error of the mean the C
code quotes (src/stats.c: from the integrated autocorrelation time, Sokal's window), which is also
printed and drawn.
Plots the blocking curves (error against log2 block size) to blocking.png.

Observables: NAME is a group under observables/ (e.g. viscosity, wall_stress); a column of a
[T][k] series is NAME[k] (e.g. center_of_mass[1] for y_cm, wall_stress[0] for the bottom wall); a
[T][k] series given without [k] is analysed column by column.  Default: viscosity, temperature and,
with a vesicle, eta_intrinsic, inclination, asphericity.

example:  tools/blocking.py run.h5 --observable inclination --observable 'center_of_mass[1]'
"""

import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402

DEFAULT = ["viscosity", "temperature"]
DEFAULT_VESICLE = ["eta_intrinsic", "inclination", "asphericity"]


def expand(run, names):
    """[(label, Series)] for the requested names; unknown names stop with the list of choices."""
    out = []
    for name in names:
        mt = re.fullmatch(r"\s*([A-Za-z_0-9/]+)\s*(?:\[\s*(\d+)\s*\])?\s*", name)
        if not mt:
            raise SystemExit("blocking.py: bad observable '%s' (expected NAME or NAME[k])" % name)
        base, col = mt.group(1), mt.group(2)
        base = base[len("observables/"):] if base.startswith("observables/") else base
        if not run.has(base):
            raise SystemExit("blocking.py: %s has no observables/%s; choose from: %s"
                             % (run.path, base, ", ".join(sorted(run.f["observables"].keys()))))
        shape = run.f["observables/%s/value" % base].shape
        if col is not None:
            if len(shape) != 2 or int(col) >= shape[1]:
                raise SystemExit("blocking.py: observables/%s has shape %s; no column %s"
                                 % (base, shape, col))
            out.append(("%s[%s]" % (base, col), run.series(base, int(col))))
        elif len(shape) == 2:
            for c in range(shape[1]):
                out.append(("%s[%d]" % (base, c), run.series(base, c)))
        else:
            out.append((base, run.series(base)))
    return out


def analyse(run, names, png):
    plt = m.setup_matplotlib()
    if not names:
        names = [n for n in DEFAULT if run.has(n)]
        if run.has_vesicle:
            names += DEFAULT_VESICLE
    obs = expand(run, names)
    run.header()
    results = []
    for label, s in obs:
        v = s.kept_value()
        bad = int((~np.isfinite(v)).sum())
        v = v[np.isfinite(v)]
        mean, err, n = m.mean_err(v)
        rows = m.blocking_table(v)
        naive = rows[0][3] if rows else float("nan")
        print()
        print("%s  [%s]" % (label, s.unit or "-"))
        print("  samples %d%s, mean %.8g, naive standard error %.3g"
              % (n, " (%d non-finite left out)" % bad if bad else "", mean, naive))
        print("  %5s %10s %8s %14s %12s  %s" % ("level", "block", "blocks", "std error",
                                               "+-", ">= %d blocks" % m.MIN_BLOCKS))
        for k, b, nb, e, de, used in rows:
            print("  %5d %10d %8d %14.6g %12.3g  %s" % (k, b, nb, e, de, "yes" if used else "-"))
        e = run.error_values(s.name, s.column)  # the values and window the summary's error uses
        err, tau, independent, short = m.mean_error(e[np.isfinite(e)], run.min_window(s.name))
        print("  error of the mean: %s   (tau_int %.3g samples from Sokal's window, %.0f "
              "independent samples; err/naive = %.3g)"
              % (m.fmt(mean, err), tau, independent, err / naive if naive > 0 else float("nan")))
        if short:
            print("  note: fewer than %.0f independent samples (or no window): the run is too short "
                  "for an error bar" % m.MIN_INDEPENDENT)
        print("  (the blocking levels above are a check: at blocks longer than tau_int they "
              "should level off near the error of the mean)")
        results.append((label, s, mean, err, rows))

    nplot = len(results)
    ncol = 1 if nplot <= 3 else 2
    nrow = (nplot + ncol - 1) // ncol
    width = 5.6 * ncol if ncol > 1 else 6.4
    fig, axes = plt.subplots(nrow, ncol, figsize=(width, 1.2 + 2.4 * nrow), squeeze=False)
    for ax in axes.flat[nplot:]:
        ax.set_visible(False)
    for ax, (label, s, mean, err, rows) in zip(axes.flat, results):
        if not rows:
            ax.text(0.5, 0.5, "too few samples", ha="center", va="center", transform=ax.transAxes)
            ax.set_title(label, fontsize=9)
            continue
        k = np.array([r[0] for r in rows])
        e = np.array([r[3] for r in rows])
        de = np.array([r[4] for r in rows])
        used = np.array([r[5] for r in rows])
        if used.any():
            m.errorbar(ax, k[used], e[used], de[used], fmt="o-", color="C0", ms=4, capsize=2)
        if (~used).any():
            m.errorbar(ax, k[~used], e[~used], de[~used], fmt="o", color="0.6", mfc="white", ms=4,
                       capsize=2)
        ax.axhline(err, color="C3", ls="--", lw=1.1)
        ax.set_ylim(bottom=0, top=max(np.nanmax(e + de), err) * 1.15 if np.isfinite(e).any()
                    else None)
        ax.set_xticks(k)
        unit = re.sub(r"\s*\(.*\)\s*$", "", s.unit or "")
        unit = "" if unit in ("-", "count") else unit.replace("^2", "\u00b2")
        ax.set_ylabel("std. error" + ("  [%s]" % unit if unit else ""))
        ax.set_xlabel(r"$\log_2$ (block size / samples)")
        ax.set_title(r"%s:  mean $%s$" % (label,
                     m.fmt(mean, err).replace("+-", r"\pm")), fontsize=9)
    from matplotlib.lines import Line2D
    handles = [Line2D([], [], color="C0", marker="o", ms=4,
                      label=r"$\geq %d$ blocks" % m.MIN_BLOCKS),
               Line2D([], [], color="0.6", marker="o", mfc="white", ms=4, ls="none",
                      label=r"$< %d$ blocks" % m.MIN_BLOCKS),
               Line2D([], [], color="C3", ls="--", lw=1.1, label="error of the mean (tau_int)")]
    height = fig.get_size_inches()[1]
    fig.suptitle("blocking analysis of %s (%d kept samples)"
                 % (os.path.basename(run.path),
                    len(results[0][1].kept_value()) if results else 0),
                 fontsize=10, y=1 - 0.08 / height, va="top")
    fig.legend(handles=handles, loc="upper center", ncol=3, frameon=False,
               bbox_to_anchor=(0.5, 1 - 0.33 / height))
    fig.tight_layout()
    fig.subplots_adjust(top=1 - 0.95 / height)
    fig.savefig(png)
    plt.close(fig)
    print()
    print("wrote %s" % png)


def main():
    p = m.parser(__doc__)
    p.add_argument("--observable", action="append", default=[], metavar="NAME",
                   help="observable to analyse (repeatable): a name under observables/, or "
                        "NAME[k] for column k of a [T][k] series")
    args = p.parse_args()
    m.each_file(args, lambda run, out: analyse(run, args.observable, out("blocking.png")))


if __name__ == "__main__":
    m.guarded(main)
