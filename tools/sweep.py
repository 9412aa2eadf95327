#!/usr/bin/python3
"""Aggregate the runs of a job-array sweep of mpcves.

For each file: one table row with the swept parameters (vesicle.viscosity_contrast lambda,
vesicle.bending kappa*, vesicle.reduced_area S*, solvent.dt, run.seed) and the means +- block
errors, over the samples after each file's discard fraction, of eta_I, Theta, A and y_cm with a
vesicle, and of the wall-stress viscosity eta (all runs).  Writes the table to sweep.csv and plots
<eta_I> and <Theta> against lambda with error bars, one line per (kappa*, S*) (and per dt when
the files differ in dt); runs with the same parameters and lambda (e.g. seeds) are averaged, their
errors combined as independent.  Without vesicle runs, sweep.png shows <eta> against dt with the
formula instead.

A file that cannot be read (e.g. not yet written) is reported and left out; checkpoints
(*.ckpt.h5, which a glob such as runs/*.h5 also matches) are skipped.

example:  tools/sweep.py runs/lambda_*.h5 -o plots/
"""

import csv
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402

COLUMNS = ["file", "vesicle", "viscosity_contrast", "bending", "reduced_area", "dt", "seed",
           "cells_x", "cells_y", "samples", "span_tau_c",
           "eta_I", "eta_I_err", "theta", "theta_err", "A", "A_err", "y_cm", "y_cm_err",
           "eta", "eta_err", "eta_poiseuille", "eta_poiseuille_err", "eta_formula"]


def row_of(path, discard):
    with m.Run(path, discard) as run:
        r = {c: np.nan for c in COLUMNS}
        r["file"] = path
        r["vesicle"] = int(run.has_vesicle)
        r["dt"] = run.dt
        r["seed"] = int(run.pnum("run", "seed", 0))
        r["cells_x"], r["cells_y"] = run.cells_x, run.cells_y
        r["eta_formula"] = run.pnum("derived", "eta_formula")
        if run.has("viscosity"):
            s = run.series("viscosity")
            r["eta"], r["eta_err"], r["samples"] = m.mean_err(s.kept_value())
        else:
            r["samples"] = int(run.series("temperature").kept.sum())
        if run.has("poiseuille_viscosity"):
            s = run.series("poiseuille_viscosity")
            r["eta_poiseuille"], r["eta_poiseuille_err"], _ = m.mean_err(s.kept_value())
        if run.has_vesicle:
            for key in ("viscosity_contrast", "bending", "reduced_area"):
                r[key] = run.pnum("vesicle", key)
            for key, name, col in (("eta_I", "eta_intrinsic", None), ("theta", "inclination", None),
                                   ("A", "asphericity", None), ("y_cm", "center_of_mass", 1)):
                s = run.series(name, col)
                r[key], r[key + "_err"], n = m.mean_err(s.kept_value())
                r["samples"] = n
            s = run.series("inclination")
            if s.kept.any():
                r["span_tau_c"] = (s.time[-1] - run.discard_step() * run.dt) / run.tau_c
        return r


def cell(v, e=None):
    if e is None:
        return "-" if isinstance(v, float) and not np.isfinite(v) else "%g" % v
    return "-" if not np.isfinite(v) else m.fmt(v, e)


def print_table(rows):
    hdr = ("%-22s %6s %7s %5s %7s %5s %6s %7s %15s %15s %16s %14s %15s"
           % ("file", "lambda", "kappa*", "S*", "dt", "seed", "samp.", "tau_c", "eta_I",
              "Theta [rad]", "A", "y_cm [a]", "eta"))
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        name = os.path.basename(r["file"])
        if len(name) > 22:
            name = name[:10] + "~" + name[-11:]
        print("%-22s %6s %7s %5s %7g %5d %6d %7s %15s %15s %16s %14s %15s"
              % (name, cell(r["viscosity_contrast"]), cell(r["bending"]), cell(r["reduced_area"]),
                 r["dt"], r["seed"], r["samples"],
                 "-" if not np.isfinite(r["span_tau_c"]) else "%.3g" % r["span_tau_c"],
                 cell(r["eta_I"], r["eta_I_err"]), cell(r["theta"], r["theta_err"]),
                 cell(r["A"], r["A_err"]), cell(r["y_cm"], r["y_cm_err"]),
                 cell(r["eta"], r["eta_err"]) if np.isfinite(r["eta"]) else
                 (cell(r["eta_poiseuille"], r["eta_poiseuille_err"]) + " P"
                  if np.isfinite(r["eta_poiseuille"]) else "-")))
    if any(not np.isfinite(r["eta"]) and np.isfinite(r["eta_poiseuille"]) for r in rows):
        print("(P: no moving walls; eta from the Poiseuille fit)")


def combine(vals, errs):
    vals, errs = np.asarray(vals, float), np.asarray(errs, float)
    return vals.mean(), np.sqrt((errs ** 2).sum()) / len(vals)


def plot(rows, png):
    plt = m.setup_matplotlib()
    ves = [r for r in rows if r["vesicle"]]
    if ves:
        dts = sorted({r["dt"] for r in ves})
        groups = {}
        for r in ves:
            key = (r["bending"], r["reduced_area"], r["dt"] if len(dts) > 1 else None)
            groups.setdefault(key, []).append(r)
        fig, axes = plt.subplots(1, 2, figsize=(10.0, 4.6))
        ng = len(groups)
        lam_all = sorted({r["viscosity_contrast"] for r in ves})
        logx = len(lam_all) > 1 and lam_all[-1] / lam_all[0] >= 8
        for gi, (key, rs) in enumerate(sorted(groups.items(), key=lambda kv: kv[0][:2])):
            lams = sorted({r["viscosity_contrast"] for r in rs})
            label = r"$\kappa^*$ = %g, $S^*$ = %g" % key[:2]
            if key[2] is not None:
                label += ", dt = %g" % key[2]
            nrep = max(sum(1 for r in rs if r["viscosity_contrast"] == lam) for lam in lams)
            if nrep > 1:
                label += " (up to %d runs averaged)" % nrep
            for ax, q in zip(axes, ("eta_I", "theta")):
                pts = [combine([r[q] for r in rs if r["viscosity_contrast"] == lam],
                               [r[q + "_err"] for r in rs if r["viscosity_contrast"] == lam])
                       for lam in lams]
                # a small sideways shift keeps the error bars of different lines apart
                shift = 0.015 * (gi - 0.5 * (ng - 1))
                xs = [lam * (1 + shift) if logx else lam + shift * (lam_all[-1] - lam_all[0] or 1)
                      for lam in lams]
                ax.errorbar(xs, [p[0] for p in pts], [p[1] for p in pts], fmt="o-", ms=4,
                            capsize=3, color="C%d" % gi, label=label)
        axes[0].set_ylabel(r"$\langle\eta_I\rangle$")
        axes[0].axhline(0, color="k", lw=0.6)
        axes[1].set_ylabel(r"$\langle\Theta\rangle$  [rad]")
        for ax in axes:
            ax.set_xlabel(r"viscosity contrast $\lambda$")
            if logx:
                ax.set_xscale("log")
                ax.set_xticks(lam_all)
                ax.set_xticklabels(["%g" % v for v in lam_all])
                ax.minorticks_off()
            ax.margins(x=0.08)
        handles, labels = axes[0].get_legend_handles_labels()
        height = fig.get_size_inches()[1]
        fig.suptitle("sweep of %d vesicle run%s (means over the samples after discard, "
                     "block errors)" % (len(ves), "s" if len(ves) > 1 else ""), fontsize=10,
                     y=1 - 0.08 / height, va="top")
        ncol = min(len(handles), 3)
        fig.legend(handles, labels, loc="upper center", ncol=ncol, frameon=False,
                   bbox_to_anchor=(0.5, 1 - 0.33 / height))
        fig.tight_layout()
        fig.subplots_adjust(top=1 - (0.75 + 0.2 * ((len(handles) - 1) // ncol)) / height)
    else:
        sol = [r for r in rows if np.isfinite(r["eta"])]
        fig, ax = plt.subplots(figsize=(6.0, 4.3))
        if sol:
            sol = sorted(sol, key=lambda r: r["dt"])
            ax.errorbar([r["dt"] for r in sol], [r["eta"] for r in sol],
                        [r["eta_err"] for r in sol], fmt="o", ms=4, capsize=3, color="C0",
                        label="measured (wall stress)")
            ax.plot([r["dt"] for r in sol], [r["eta_formula"] for r in sol], "s--", ms=3,
                    color="C3", lw=1.0, label="formula")
            dts = sorted({r["dt"] for r in sol})
            if len(dts) > 1 and dts[-1] / dts[0] >= 8:
                ax.set_xscale("log")
                ax.set_xticks(dts)
                ax.set_xticklabels(["%g" % d for d in dts])
                ax.minorticks_off()
            ax.margins(x=0.08)
            ax.legend(loc="best")
        else:
            ax.text(0.5, 0.5, "no viscosity in these files", ha="center", va="center",
                    transform=ax.transAxes)
        ax.set_xlabel(r"time step $dt$")
        ax.set_ylabel(r"$\langle\eta\rangle$  [$m/t$]")
        ax.set_title("sweep of %d solvent run%s" % (len(rows), "s" if len(rows) > 1 else ""),
                     fontsize=10)
        fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)


def main():
    p = m.parser(__doc__, multi=True)
    p.add_argument("--csv", default=None, metavar="PATH",
                   help="CSV output (default: OUTDIR/[prefix]sweep.csv)")
    args = p.parse_args()
    rows, failed = [], 0
    ckpt = [f for f in args.files if f.endswith(".ckpt.h5")]
    if ckpt:
        print("note: %d checkpoint file%s (*.ckpt.h5) skipped" % (len(ckpt), "s" if len(ckpt) > 1
                                                                 else ""), file=sys.stderr)
    for path in (f for f in args.files if not f.endswith(".ckpt.h5")):
        try:
            rows.append(row_of(path, args.discard))
        except (SystemExit, KeyError, OSError, ValueError) as e:
            failed += 1
            print("warning: %s left out: %s" % (path, e), file=sys.stderr)
    if not rows:
        raise SystemExit("sweep.py: no readable file")
    def nan_last(x):
        return (1, 0.0) if not np.isfinite(x) else (0, x)

    rows.sort(key=lambda r: (-r["vesicle"], nan_last(r["bending"]), nan_last(r["reduced_area"]),
                             r["dt"], nan_last(r["viscosity_contrast"]), r["seed"], r["file"]))
    print_table(rows)
    first = args.files[0]
    csv_path = args.csv or m.out_path(args, first, "sweep.csv", False)
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(COLUMNS)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], str) else
                        ("" if isinstance(r[c], float) and not np.isfinite(r[c]) else
                         "%.10g" % r[c]) for c in COLUMNS])
    png = m.out_path(args, first, "sweep.png", False)
    plot(rows, png)
    print()
    print("%d run%s%s" % (len(rows), "s" if len(rows) != 1 else "",
                          ", %d left out" % failed if failed else ""))
    print("wrote %s" % csv_path)
    print("wrote %s" % png)


if __name__ == "__main__":
    m.guarded(main)
