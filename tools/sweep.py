#!/usr/bin/python3
"""Aggregate the runs of a job-array sweep of mpcves.

For each file: one table row with the swept parameters (vesicle.viscosity_contrast lambda,
vesicle.bending kappa*, vesicle.reduced_area S*, solvent.dt, run.seed) and the means +- block
errors, over the samples after each file's discard fraction, of eta_I, Theta, A and y_cm with a
vesicle, and of the wall-stress viscosity eta (all runs).  Writes the table to sweep.csv and plots
<eta_I> and <Theta> against lambda with error bars, one line per (kappa*, S*) (and per dt when
the files differ in dt); runs with the same parameters and lambda (e.g. seeds) are averaged, the
error from their scatter when there are 3 or more, else their errors combined as independent.  Without vesicle runs, sweep.png shows <eta> against dt with the
formula instead.

A file that cannot be read (e.g. not yet written) is reported and left out; checkpoints
(*.ckpt.h5, which a glob such as runs/*.h5 also matches) are skipped.

example:  tools/sweep.py runs/lambda_*.h5 -o plots/

With one argument that is a CSV of sweep directories (a DIR/sweep.csv, or --csv's file): the
figures again from it, without the runs.

With one argument that is a sweep directory (written by `mpcves sweep`, it holds points.tsv): one
CSV row per point (DIR/sweep.csv), finished or not, with its status, overrides, the simulated time
in tau_c, the core-hours (ranks x the loop's wall time of every leg, from the point's run.log) and
every mean with its block error (eta, both eta_I estimators, Theta, A, sqrt(Lambda_M),
sqrt(Lambda_m), y_cm, and the rms fluctuations sigma_Theta, sigma_A, sigma_M, sigma_m, sigma_cm,
whose errors come from the block error of the squared deviations; sigma_cm also about the channel's
centre line, sqrt(<(y_cm - L_y/2)^2>), as sigma_cm_centre_over_R0); and the analogues of figures 2,
4, 6, 7, 8 and 10 of the paper against lambda (one panel per S*, one line per kappa/(kT R0)), with
the Keller-Skalak tank-treading-to-tumbling lambda_c of each S* as a dashed line, computed here
from the ellipse of that reduced area.

example:  tools/sweep.py runs/grid            # DIR/sweep.csv, DIR/fig02_eta_I.png, ...

Several sweep directories are read as one table (e.g. one per kappa), written to the first one or to
-o OUTDIR; their directory column then reads SWEEP/pNNNN.
"""

import csv
import os
import re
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
            r["eta"], r["eta_err"], r["samples"] = run.mean_err("viscosity")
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
                r[key], r[key + "_err"], n = run.mean_err(name, col)
                r["samples"] = n
            s = run.series("inclination")
            if s.kept.any():
                r["span_tau_c"] = run.kept_span(s) / run.tau_c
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
    """Mean of runs of one point (seeds, or runs of other lengths) and its error: from their
    scatter (sd / sqrt(N)) when there are at least MIN_SEEDS_FOR_SCATTER of them, else their
    quoted errors combined as independent, each weighted by 1/err^2 (a short run counts for less
    than a long one)."""
    vals, errs = np.asarray(vals, float), np.asarray(errs, float)
    ok = np.isfinite(vals)
    vals, errs = vals[ok], errs[ok]
    if len(vals) == 0:
        return float("nan"), float("nan")
    if len(vals) >= MIN_SEEDS_FOR_SCATTER:
        return vals.mean(), vals.std(ddof=1) / np.sqrt(len(vals))
    if np.all(np.isfinite(errs) & (errs > 0)):
        w = 1 / errs ** 2
        return float((w * vals).sum() / w.sum()), float(1 / np.sqrt(w.sum()))
    return vals.mean(), np.sqrt((errs ** 2).sum()) / len(vals)


# replicas from which their own scatter gives the error of their mean (with fewer, one sd from
# two values is itself uncertain by 70 %)
MIN_SEEDS_FOR_SCATTER = 3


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
                m.errorbar(ax, xs, [p[0] for p in pts], [p[1] for p in pts], fmt="o-", ms=4,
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
                     "errors of the mean)" % (len(ves), "s" if len(ves) > 1 else ""), fontsize=10,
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
            m.errorbar(ax, [r["dt"] for r in sol], [r["eta"] for r in sol],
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


# ----------------------------------------------------------------------------------------------
# Sweep directories (mpcves sweep)

def keller_skalak_lambda_c(s_star):
    """lambda_c = 2a/(a - b) of the ellipse of semi-axes a > b whose reduced area is s_star:
    S* = 4 pi^2 a b / L0^2 with L0 its perimeter (DESIGN.md; 3.66 at S* = 0.80, 6.44 at 0.95).
    With L0 = 2 pi, a b = S*; a follows from perimeter(a, S*/a) = 2 pi by bisection, the perimeter
    from the trapezoid rule on the periodic integrand (exact to round-off at 512 nodes)."""
    if not 0 < s_star < 1:
        return float("inf")
    t = np.linspace(0.0, 2 * np.pi, 512, endpoint=False)
    sin2, cos2 = np.sin(t) ** 2, np.cos(t) ** 2

    def perimeter(a):
        b = s_star / a
        return 2 * np.pi * np.sqrt(a * a * sin2 + b * b * cos2).mean()

    lo, hi = np.sqrt(s_star), np.pi / 2  # a circle (too short), a needle of length pi (4a = 2 pi)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if perimeter(mid) < 2 * np.pi else (lo, mid)
    a = 0.5 * (lo + hi)
    b = s_star / a
    return 2 * a / (a - b)


# CSV columns of a sweep directory: the point, then mean and error of each quantity.
DIR_HEAD = ["id", "directory", "status", "overrides", "viscosity_contrast", "bending",
            "reduced_area", "dt", "seed", "ranks", "steps", "samples", "tau_c",
            "tau_c_simulated", "tau_c_kept", "core_hours", "eta_out", "eta_out_from_formula"]
DIR_QUANT = ["eta", "eta_I_strip", "sigma_eta_I_strip", "sigma_eta_I_strip_tau_c", "eta_I", "eta_I_stresslet", "theta", "sigma_theta", "A", "sigma_A",
             "sqrt_lambda_M", "sigma_M", "sqrt_lambda_m", "sigma_m", "y_cm", "sigma_cm",
             "sigma_cm_over_R0", "sigma_cm_centre_over_R0", "temperature", "membrane_kT"]
DIR_COLUMNS = DIR_HEAD + [c for q in DIR_QUANT for c in (q, q + "_err")]


def rms_err(v, centre=None):
    """(rms deviation, its error) of v about its mean, or about centre: the error from the block
    error of the squared deviations, d(sigma) = d(sigma^2) / (2 sigma)."""
    v = np.asarray(v, float)
    v = v[np.isfinite(v)]
    if len(v) < 2:
        return float("nan"), float("nan")
    d2 = (v - (v.mean() if centre is None else centre)) ** 2
    m2, e2, _ = m.mean_err(d2)
    sd = np.sqrt(m2)
    return sd, (e2 / (2 * sd) if sd > 0 else float("nan"))


def log_core_hours(path):
    """Core-hours of the legs in a run.log: ranks (banner) x the loop's seconds (timer line). A leg
    killed without a summary (no SIGTERM) counts from its last progress line: its steps since the
    leg began, times the particles, over the rate that line gives."""
    if not os.path.isfile(path):  # none yet, or not a regular file (open would wait on a FIFO)
        return float("nan"), 0
    try:
        with open(path, errors="replace") as fh:
            text = fh.read()
    except OSError:
        return float("nan"), 0
    total, legs = 0.0, 0
    leg = None  # the open leg: ranks, particles, first step, last progress (step, rate)
    start = 0

    def close_killed():
        nonlocal total, legs
        if leg and leg["rate"] and leg["particles"]:
            total += leg["ranks"] * (leg["step"] - leg["start"]) * leg["particles"] / leg["rate"]
            legs += 1

    for line in text.splitlines():
        r = re.match(r"restarted from .* at step (\d+)", line)
        if r:
            start = int(r.group(1))
        b = re.match(r"mpcves \S+: .* on (\d+) ranks?,", line)
        if b:
            close_killed()
            leg = dict(ranks=int(b.group(1)), particles=0, start=start, step=start, rate=0.0)
            start = 0
            continue
        if leg is None:
            continue
        n = re.match(r"\s+box .*, (\d+) particles", line)
        if n:
            leg["particles"] = int(n.group(1))
        g = re.match(r"step (\d+)/\d+ .* ([0-9.eE+-]+) updates/s", line)
        if g:
            leg["step"], leg["rate"] = int(g.group(1)), float(g.group(2))
        u = re.match(r"\S+ particle updates in ([0-9.eE+-]+) s", line)
        if u:
            total += leg["ranks"] * float(u.group(1))
            legs += 1
            leg = None
    close_killed()
    return (total / 3600.0 if legs else float("nan")), legs


def point_row(d, pid, pdir, overrides, discard):
    r = {c: np.nan for c in DIR_COLUMNS}
    r.update(id=int(pid), directory=pdir, overrides=overrides)
    pd = os.path.join(d, pdir)
    ov = dict(o.split("=", 1) for o in overrides.split() if "=" in o)
    for key, col in (("vesicle.viscosity_contrast", "viscosity_contrast"),
                     ("vesicle.bending", "bending"), ("vesicle.reduced_area", "reduced_area"),
                     ("run.seed", "seed")):
        try:
            r[col] = float(ov[key])
        except (KeyError, ValueError):
            pass
    out = os.path.join(pd, "out.h5")
    if os.path.exists(os.path.join(pd, "done")):
        r["status"] = "finished"
    elif os.path.exists(os.path.join(pd, "failed")):
        with open(os.path.join(pd, "failed"), errors="replace") as fh:
            r["status"] = "failed: " + fh.readline().strip()
    elif os.path.exists(out):
        r["status"] = "unfinished"
    else:
        r["status"] = "not run"
    r["core_hours"], _ = log_core_hours(os.path.join(pd, "run.log"))
    if not os.path.exists(out) or r["status"].startswith("failed"):
        return r
    try:
        run = m.Run(out, discard)
    except SystemExit as e:
        r["status"] += " (output unreadable: %s)" % e
        return r
    with run:
        r["dt"] = run.dt
        r["seed"] = int(run.pnum("run", "seed", 0))
        r["ranks"] = run.pnum("derived", "ranks")
        r["steps"] = run.steps
        s = run.series("temperature")
        r["samples"] = int(s.kept.sum())
        if len(s):
            r["steps"] = int(s.step[-1])
        r["temperature"], r["temperature_err"], _ = m.mean_err(s.kept_value())
        if run.has("viscosity"):
            r["eta"], r["eta_err"], _ = run.mean_err("viscosity")
        if not run.has_vesicle:
            return r
        for key in ("viscosity_contrast", "bending", "reduced_area"):
            r[key] = run.pnum("vesicle", key)
        r["tau_c"] = run.tau_c
        r["eta_out"] = run.pnum("derived", "eta_out")
        r["eta_out_from_formula"] = run.pnum("derived", "eta_out_from_formula")
        R0 = run.pnum("vesicle", "radius")
        for q, name, col in (("eta_I_strip", "eta_intrinsic_strip", None),
                             ("eta_I", "eta_intrinsic", None),
                             ("eta_I_stresslet", "eta_intrinsic_stresslet", None),
                             ("theta", "inclination", None), ("A", "asphericity", None),
                             ("y_cm", "center_of_mass", 1),
                             ("membrane_kT", "membrane_temperature", None)):
            if not run.has(name):
                continue
            v = run.series(name, col).kept_value()
            r[q], r[q + "_err"], _ = run.mean_err(name, col)
            if q == "eta_I_strip" and run.tau_c > 0:  # rms of its 1 tau_c means (the paper's
                s_all = run.series(name)              # bars are of smoothed values)
                t = s_all.time[s_all.kept] / run.tau_c
                k = np.floor(t - t[0]).astype(int) if len(t) else np.array([], int)
                if len(k) and k.max() >= 2:
                    cnt = np.bincount(k)
                    full = cnt >= 0.5 * np.median(cnt[cnt > 0])  # not a last, partial window
                    w = np.bincount(k, weights=v)[full] / cnt[full]
                    r["sigma_eta_I_strip_tau_c"], r["sigma_eta_I_strip_tau_c_err"] = rms_err(w)
            if q in ("theta", "A", "y_cm", "eta_I_strip"):
                sd = {"theta": "sigma_theta", "A": "sigma_A", "y_cm": "sigma_cm",
                      "eta_I_strip": "sigma_eta_I_strip"}[q]
                r[sd], r[sd + "_err"] = rms_err(v)
        r["sigma_cm_over_R0"] = r["sigma_cm"] / R0
        r["sigma_cm_over_R0_err"] = r["sigma_cm_err"] / R0
        if run.has("center_of_mass"):  # about the channel's centre line instead of the run's mean
            sd, e = rms_err(run.series("center_of_mass", 1).kept_value(),
                            0.5 * run.pnum("box", "cells_y"))
            r["sigma_cm_centre_over_R0"], r["sigma_cm_centre_over_R0_err"] = sd / R0, e / R0
        g = run.series("gyration_eigenvalues")
        for k, q, sd in ((0, "sqrt_lambda_M", "sigma_M"), (1, "sqrt_lambda_m", "sigma_m")):
            v = np.sqrt(np.clip(g.kept_value()[:, k], 0, None))
            r[q], r[q + "_err"], _ = m.mean_err(v)
            r[sd], r[sd + "_err"] = rms_err(v)
        s = run.series("inclination")
        if len(s) and run.tau_c > 0:
            r["tau_c_simulated"] = s.time[-1] / run.tau_c
            r["tau_c_kept"] = run.kept_span(s) / run.tau_c
    return r


def read_points(d):
    path = os.path.join(d, "points.tsv")
    with m.open_text(path, "the points.tsv that mpcves sweep writes") as fh:
        rows = list(csv.reader(fh, delimiter="\t"))
    if not rows or rows[0][:2] != ["id", "directory"]:
        raise SystemExit("sweep.py: %s is not a table of mpcves sweep (write it again with "
                         "mpcves sweep SWEEP -o %s)" % (path, d))
    out = []
    for n, r in enumerate(rows[1:], 2):
        if not r:
            continue
        if len(r) < 2 or not r[0].isdigit() or not r[1]:
            raise SystemExit("sweep.py: %s:%d: not a point's row (id, directory, overrides); "
                             "write the table again with mpcves sweep SWEEP -o %s" % (path, n, d))
        out.append((r[0], r[1], r[2] if len(r) > 2 else ""))
    return out


# (quantity, ylabel, error-bar column or None) per figure; the second entry an open-symbol series
FIGURES = [
    ("fig02_eta_I", [("eta_I_strip", "strip"), ("eta_I", "wall stress"),
                     ("eta_I_stresslet", "stresslet (membrane part)")],
     r"$\langle\eta_I\rangle$", "paper fig. 2: intrinsic viscosity"),
    ("fig04_theta", [("theta", r"$\langle\Theta\rangle$"), ("sigma_theta", r"$\sigma_\Theta$")],
     r"$\langle\Theta\rangle$, $\sigma_\Theta$  [rad]", "paper fig. 4: inclination"),
    ("fig06_asphericity", [("A", r"$\langle A\rangle$")], r"$\langle A\rangle$",
     "paper fig. 6: asphericity"),
    ("fig07_eigenvalues", [("sqrt_lambda_M", r"$\langle\sqrt{\Lambda_M}\rangle$"),
                           ("sqrt_lambda_m", r"$\langle\sqrt{\Lambda_m}\rangle$")],
     r"$\langle\sqrt{\Lambda}\rangle$  [a]", "paper fig. 7: gyration eigenvalues"),
    ("fig08_sigma_eigenvalues", [("sigma_M", r"$\sigma_M$"), ("sigma_m", r"$\sigma_m$")],
     r"$\sigma_M$, $\sigma_m$  [a]", "paper fig. 8: rms of the eigenvalues"),
    ("fig10_sigma_cm", [("sigma_cm_over_R0", r"$\sigma_{cm}/R_0$ about the mean"),
                        ("sigma_cm_centre_over_R0", r"about $L_y/2$")], r"$\sigma_{cm}/R_0$",
     "paper fig. 10: rms of y_cm"),
]


# columns whose rms fluctuation the paper draws as its error bars
RMS_OF = {"eta_I_strip": "sigma_eta_I_strip_tau_c", "A": "sigma_A"}


def plot_dir(rows, outdir, strip_only=False):
    """The figures; returns the paths written."""
    ves = [r for r in rows if np.isfinite(r["viscosity_contrast"]) and np.isfinite(r["theta"])]
    if not ves:
        return []
    plt = m.setup_matplotlib()
    s_values = sorted({r["reduced_area"] for r in ves})
    kappas = sorted({r["bending"] for r in ves})
    lam_c = {s: keller_skalak_lambda_c(s) for s in s_values}
    written = []
    for name, series, ylabel, title in FIGURES:
        if strip_only and name == "fig02_eta_I":
            series = series[:1]
        one_panel = name == "fig07_eigenvalues"  # the paper draws both S* in one panel there
        panels = [None] if one_panel else s_values
        fig, axes = plt.subplots(1, len(panels), figsize=(5.0 * len(panels), 4.2), squeeze=False)
        for pi, s_star in enumerate(panels):
            ax = axes[0][pi]
            marked = False
            for gi, (sv, kappa) in enumerate((sv, k) for sv in s_values for k in kappas):
                if s_star is not None and sv != s_star:
                    continue
                rs = [r for r in ves if r["reduced_area"] == sv and r["bending"] == kappa]
                if not rs:
                    continue
                lams = sorted({r["viscosity_contrast"] for r in rs})
                color = "C%d" % (kappas.index(kappa) + (len(kappas) * s_values.index(sv)
                                                        if one_panel else 0))
                for si, (q, qlabel) in enumerate(series):
                    pts = [combine([r[q] for r in rs if r["viscosity_contrast"] == lam],
                                   [r[q + "_err"] for r in rs if r["viscosity_contrast"] == lam])
                           for lam in lams]
                    label = r"$\kappa^*$ = %g" % kappa + (", $S^*$ = %g" % sv if one_panel else "")
                    if len(series) > 1:
                        label += ", " + qlabel
                    m.errorbar(ax, lams, [p[0] for p in pts], [p[1] for p in pts],
                               fmt=("o-", "s--", "^:")[si % 3], ms=4, capsize=3, color=color,
                               mfc=color if si == 0 else "none", label=label)
                    # a point not finished (running or stopped): an open marker over its mean so far
                    running = [(lam, p[0]) for lam, p in zip(lams, pts)
                               if all(r["status"] != "finished" for r in rs
                                      if r["viscosity_contrast"] == lam)]
                    if running and si == 0:
                        ax.plot([x for x, _ in running], [y for _, y in running], "o", ms=7,
                                mfc="white", mec=color, zorder=5,
                                label=None if marked else "open: not finished")
                        marked = True
                    rms = RMS_OF.get(q)
                    if rms:  # the paper's error bars: the rms fluctuation, drawn thin and light
                        sd = [[r[rms] for r in rs if r["viscosity_contrast"] == lam and
                               np.isfinite(r[rms])] for lam in lams]
                        sd = [float(np.mean(v)) if v else 0.0 for v in sd]  # none: no bar
                        if any(sd):
                            m.errorbar(ax, lams, [p[0] for p in pts], sd, fmt="none", elinewidth=4,
                                       alpha=0.2, color=color,
                                       label=("rms of 1 $\\tau_c$ means" if q == "eta_I_strip"
                                              else "rms") + " (the paper's bars)"
                                       if gi == 0 and si == 0 else None)
                if name == "fig10_sigma_cm":  # the paper's TT-regime finding, sqrt(kT R0/kappa)
                    ax.axhline(np.sqrt(1.0 / kappa), color=color, lw=0.8, ls=":")
            for sv in (s_values if one_panel else [s_star]):
                if np.isfinite(lam_c[sv]):
                    ax.axvline(lam_c[sv], color="k", lw=0.9,
                               ls="--" if not one_panel or sv == s_values[0] else "-",
                               label=r"Keller-Skalak $\lambda_c$ = %.2f ($S^*$ = %g)"
                               % (lam_c[sv], sv))
            ax.set_xlabel(r"viscosity contrast $\lambda$")
            ax.set_ylabel(ylabel)
            if not one_panel:
                ax.set_title("$S^*$ = %g" % s_star, fontsize=10)
            ax.legend(loc="best")
        # two lines: one panel is too narrow for the title and its key on one
        fig.suptitle(title + "\n(means after discard, bars: errors of the mean%s)"
                     % ("; dotted: $\\sqrt{k_BT R_0/\\kappa}$" if name == "fig10_sigma_cm" else ""),
                     fontsize=10)
        fig.tight_layout()
        path = os.path.join(outdir, name + ".png")
        fig.savefig(path)
        plt.close(fig)
        written.append(path)
    return written


def main_dir(dirs, args):
    """Rows of one or several sweep directories (several: the directory column names each
    point's sweep, e.g. kappa/p0003), written to the first one unless -o says otherwise."""
    rows = []
    names = [os.path.basename(os.path.normpath(d)) for d in dirs]
    if len(set(names)) < len(names):  # two sweeps of one name: label them by their whole path
        names = [os.path.normpath(d) for d in dirs]
    for d, name in zip(dirs, names):
        for pid, pdir, ov in read_points(d):
            r = point_row(d, pid, pdir, ov, args.discard)
            if len(dirs) > 1:
                r["directory"] = os.path.join(name, pdir)
            rows.append(r)
    outdir = args.outdir or dirs[0]
    m.make_dir(outdir)
    csv_path = args.csv or os.path.join(outdir, (args.prefix or "") + "sweep.csv")
    with open(csv_path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(DIR_COLUMNS)
        for r in rows:
            w.writerow([r[c] if isinstance(r[c], str) else
                        ("" if not np.isfinite(r[c]) else "%.10g" % r[c]) for c in DIR_COLUMNS])
    hdr = "%-5s %-16s %-11s %7s %7s %5s %8s %7s %7s %16s %16s %16s %16s" % (
        "point", "directory", "status", "lambda", "kappa*", "S*", "steps", "tau_c", "core-h",
        "eta_I (strip)", "eta_I (wall)", "Theta [rad]", "A")
    print(hdr)
    print("-" * len(hdr))
    for r in rows:
        print("%-5d %-16s %-11s %7s %7s %5s %8s %7s %7s %16s %16s %16s %16s" % (
            r["id"], r["directory"], r["status"].split(":")[0][:11], cell(r["viscosity_contrast"]),
            cell(r["bending"]), cell(r["reduced_area"]), cell(r["steps"]),
            "-" if not np.isfinite(r["tau_c_simulated"]) else "%.3g" % r["tau_c_simulated"],
            "-" if not np.isfinite(r["core_hours"]) else "%.3g" % r["core_hours"],
            cell(r["eta_I_strip"], r["eta_I_strip_err"]), cell(r["eta_I"], r["eta_I_err"]),
            cell(r["theta"], r["theta_err"]), cell(r["A"], r["A_err"])))
    for r in rows:
        if r["status"].startswith("failed"):
            print("point %d (%s) %s" % (r["id"], r["directory"], r["status"]))
    s_values = sorted({r["reduced_area"] for r in rows if np.isfinite(r["reduced_area"])})
    for s_star in s_values:
        print("Keller-Skalak lambda_c(S* = %g) = %.3f" % (s_star, keller_skalak_lambda_c(s_star)))
    hours = [r["core_hours"] for r in rows if np.isfinite(r["core_hours"])]
    print()
    print("%d point%s, %d finished; %.3g core-hours so far" % (
        len(rows), "s" if len(rows) != 1 else "",
        sum(1 for r in rows if r["status"] == "finished"), sum(hours)))
    print("wrote %s" % csv_path)
    for path in plot_dir(rows, outdir, args.strip_only):
        print("wrote %s" % path)


def main_csv(path, args):
    """The figures of sweep directories again from the CSV tools/sweep.py wrote of them (their
    raw runs may be gone), into OUTDIR (default: the CSV's directory)."""
    with m.open_text(path, "a CSV that tools/sweep.py wrote of sweep directories") as fh:
        table = list(csv.reader(fh))
    if not table or table[0] != DIR_COLUMNS:
        raise SystemExit("sweep.py: %s is not the CSV of sweep directories that tools/sweep.py "
                         "writes (its columns differ)" % path)
    rows = []
    for n, values in enumerate(table[1:], 2):
        if len(values) != len(DIR_COLUMNS):
            raise SystemExit("sweep.py: %s:%d: %d columns, not the header's %d (write the CSV again "
                             "with tools/sweep.py DIR)" % (path, n, len(values), len(DIR_COLUMNS)))
        r = {}
        for c, v in zip(DIR_COLUMNS, values):
            try:
                if c in ("directory", "status", "overrides"):
                    r[c] = v
                elif c == "id":
                    r[c] = int(v)
                else:
                    r[c] = float(v) if v != "" else float("nan")
            except ValueError:
                raise SystemExit("sweep.py: %s:%d: column %s: '%s' is not a number (write the CSV "
                                 "again with tools/sweep.py DIR)" % (path, n, c, v))
        rows.append(r)
    outdir = args.outdir or os.path.dirname(os.path.abspath(path))
    m.make_dir(outdir)
    print("%d points from %s, %d finished" % (len(rows), path,
                                              sum(1 for r in rows if r["status"] == "finished")))
    for png in plot_dir(rows, outdir, args.strip_only):
        print("wrote %s" % png)


def main():
    p = m.parser(__doc__, multi=True)
    p.add_argument("--csv", default=None, metavar="PATH",
                   help="CSV output (default: OUTDIR/[prefix]sweep.csv)")
    p.add_argument("--strip-only", action="store_true",
                   help="sweep directories: fig. 2 with the strip's eta_I alone (the recommended "
                        "estimator), not beside the wall stress and the stresslet")
    args = p.parse_args()
    if len(args.files) == 1 and args.files[0].endswith(".csv"):
        return main_csv(args.files[0], args)
    if any(os.path.isdir(f) for f in args.files):
        for f in args.files:
            if not os.path.exists(os.path.join(f, "points.tsv")):
                raise SystemExit("sweep.py: %s is not a sweep directory (no points.tsv); give sweep "
                                 "directories (mpcves sweep SWEEP -o DIR) or output files, not both"
                                 % f)
        return main_dir(args.files, args)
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
