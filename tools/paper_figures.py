#!/usr/bin/python3
"""The paper's time-series figures (1, 3, 5, 9) and mean shapes (11) from sweep directories.

Reads every point of the given sweep directories (written by `mpcves sweep`, run or running) and
draws, one panel per (S*, kappa/(kT R0)) (the paper's six at least), one line per lambda in --lambdas (default 1, 7, 15, the
paper's):

  fig01_eta_I_time.png   eta_I from the stress strip, averaged over windows of --smooth tau_c (the
                         paper averages over ~10 tau_c of runs > 100 tau_c long)
  fig03_theta_time.png   the inclination Theta
  fig05_A_time.png       the asphericity A
  fig09_ycm_time.png     the centre height y_cm / L_y, with the channel's centre line
  fig11_shapes.png       the mean contour in the vesicle's eigenframe (tools/shape.py's average,
                         r(phi) over 90 sectors of pi/45), in units of R0 with the unit circle, at
                         lambda = 1 and the largest lambda <= 11 present

Theta, A and y_cm are window means over 1 tau_c. The discarded leading fraction of each run is
shaded in grey. A missing point leaves its line out; a missing panel says so.

example:  tools/paper_figures.py runs/kappa runs/pe82 -o docs/img/campaign
"""

import argparse
import csv
import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402
import shape  # noqa: E402


def points(dirs):
    """[(S*, kappa*, lambda, out.h5 path)] of every point with an output file."""
    out = []
    for d in dirs:
        tsv = os.path.join(d, "points.tsv")
        if not os.path.exists(tsv):
            raise SystemExit("paper_figures.py: %s is not a sweep directory (no points.tsv)" % d)
        with m.open_text(tsv, "the points.tsv that mpcves sweep writes") as fh:
            rows = list(csv.reader(fh, delimiter="\t"))[1:]
        for r in rows:
            if len(r) < 2:
                continue
            path = os.path.join(d, r[1], "out.h5")
            if not os.path.exists(path):
                continue
            try:
                with m.Run(path) as run:
                    if not run.has_vesicle:
                        continue
                    key = (run.pnum("vesicle", "reduced_area"), run.pnum("vesicle", "bending"),
                           run.pnum("vesicle", "viscosity_contrast"))
            except (SystemExit, OSError, KeyError) as e:
                print("warning: %s left out: %s" % (path, e), file=sys.stderr)
                continue
            out.append(key + (path,))
    return out


def window_means(t, v, width):
    """Means of v over consecutive windows of t of the given width: (centres, means)."""
    t, v = np.asarray(t, float), np.asarray(v, float)
    ok = np.isfinite(v)
    t, v = t[ok], v[ok]
    if len(t) == 0:
        return np.array([]), np.array([])
    k = np.floor((t - t[0]) / width).astype(int)
    n = k.max() + 1
    cnt = np.bincount(k, minlength=n)
    s = np.bincount(k, weights=v, minlength=n)
    tc = np.bincount(k, weights=t, minlength=n)
    full = cnt > 0
    return tc[full] / cnt[full], s[full] / cnt[full]


# the paper's panels: a panel without runs stays, marked "not run"
PAPER_S = (0.80, 0.95)
PAPER_KAPPA = (6.58, 65.8, 164.5)


def panel_axes(pts):
    return (sorted(set(PAPER_S) | {p[0] for p in pts}),
            sorted(set(PAPER_KAPPA) | {p[1] for p in pts}))


def time_figure(pts, lambdas, name, series, ylabel, width, outdir, title, centre_line=False):
    plt = m.setup_matplotlib()
    s_values, kappas = panel_axes(pts)
    fig, axes = plt.subplots(len(s_values), len(kappas), figsize=(4.6 * len(kappas),
                             3.2 * len(s_values)), squeeze=False)
    styles = ["-", "--", "-.", ":"]
    colors = ["C2", "C0", "C3", "C1"]
    for i, sv in enumerate(s_values):
        for j, kap in enumerate(kappas):
            ax = axes[i][j]
            drawn = 0
            for li, lam in enumerate(lambdas):
                hit = [p for p in pts if np.isclose(p[0], sv) and np.isclose(p[1], kap) and p[2] == lam]
                if not hit:
                    continue
                try:  # a file being written, or without this series: that line is left out
                    with m.Run(hit[0][3]) as run:
                        if not run.has(series[0]):
                            continue
                        s = run.series(series[0], series[1])
                        t, _ = run.time_axis(s.time)
                        v = s.value / (run.cells_y if centre_line else 1.0)
                        tw, vw = window_means(t, v, width)
                        tdis = run.kept_start(s) / run.tau_c  # where the kept samples begin
                except (SystemExit, OSError, KeyError) as e:
                    print("warning: %s left out: %s" % (hit[0][3], e), file=sys.stderr)
                    continue
                ax.plot(tw, vw, styles[li % 4], color=colors[li % 4], lw=1.2,
                        label=r"$\lambda$ = %g" % lam)
                if np.isfinite(tdis) and tdis > 0:
                    ax.axvspan(0, tdis, color="0.9", zorder=0)
                drawn += 1
            if centre_line:
                ax.axhline(0.5, color="k", lw=0.8)
            if not drawn:
                ax.text(0.5, 0.5, "not run", transform=ax.transAxes, ha="center", va="center",
                        color="0.5")
            ax.set_title(r"$S^*$ = %g, $\kappa/(k_BTR_0)$ = %g" % (sv, kap), fontsize=9)
            ax.set_xlabel(r"$t/\tau_c$")
            ax.set_ylabel(ylabel)
            if drawn:
                ax.legend(fontsize=8, loc="best")
    fig.suptitle(title, fontsize=10)
    fig.tight_layout()
    path = os.path.join(outdir, name + ".png")
    fig.savefig(path)
    plt.close(fig)
    return path


def mean_contour(path, bins=90):
    """(x, y) of the mean contour in units of R0, or None without kept position samples."""
    with m.Run(path) as run:
        pos = run.positions()
        idx = np.flatnonzero(pos.kept)
        if len(idx) == 0:
            return None
        R0 = run.pnum("vesicle", "radius")
        lx = float(run.cells_x)
        phib = -np.pi + (np.arange(bins) + 0.5) * 2 * np.pi / bins
        rsum = np.zeros(bins)
        for j in idx:
            q, _, _ = shape.eigenframe(np.asarray(pos.value[pos.rows[j]], dtype=float), lx)
            r, _ = shape.radius_on_grid(q, phib)
            rsum += r
        r = rsum / len(idx) / R0
        return np.append(r * np.cos(phib), r[0] * np.cos(phib[0])), \
            np.append(r * np.sin(phib), r[0] * np.sin(phib[0]))


def shape_figure(pts, outdir):
    plt = m.setup_matplotlib()
    s_values, kappas = panel_axes(pts)
    fig, axes = plt.subplots(len(s_values), len(kappas), figsize=(3.6 * len(kappas),
                             3.4 * len(s_values)), squeeze=False)
    circle = np.linspace(0, 2 * np.pi, 200)
    for i, sv in enumerate(s_values):
        for j, kap in enumerate(kappas):
            ax = axes[i][j]
            here = sorted(p for p in pts if np.isclose(p[0], sv) and np.isclose(p[1], kap))
            lams = sorted({p[2] for p in here})
            chosen = [1.0] + [max([x for x in lams if 1 < x <= 11], default=None)]
            ax.plot(np.cos(circle), np.sin(circle), "k-", lw=0.8)
            for lam, mk in zip(chosen, ("o", "s")):
                hit = [p for p in here if p[2] == lam] if lam is not None else []
                try:
                    xy = mean_contour(hit[0][3]) if hit else None
                except (SystemExit, OSError, KeyError) as e:  # no positions, or unreadable
                    print("warning: %s left out: %s" % (hit[0][3], e), file=sys.stderr)
                    xy = None
                if xy is None:
                    continue
                ax.plot(xy[0], xy[1], mk, ms=3, mfc="none" if mk == "s" else None,
                        label=r"$\lambda$ = %g" % lam)
            ax.set_aspect("equal")
            ax.set_xlim(-1.6, 1.6)
            ax.set_ylim(-1.3, 1.3)
            ax.set_title(r"$S^*$ = %g, $\kappa/(k_BTR_0)$ = %g" % (sv, kap), fontsize=9)
            if ax.get_legend_handles_labels()[0]:
                ax.legend(fontsize=8, loc="upper right")
            else:
                ax.text(0, 0, "not run", ha="center", va="center", color="0.5")
    fig.suptitle("paper fig. 11: mean shapes in the eigenframe (units of $R_0$; line: unit circle)",
                 fontsize=10)
    fig.tight_layout()
    path = os.path.join(outdir, "fig11_shapes.png")
    fig.savefig(path)
    plt.close(fig)
    return path


def lambda_list(text):
    """argparse type of --lambdas: numbers >= 0 separated by commas."""
    try:
        return [m.nonnegative(x.strip()) for x in text.split(",")]
    except argparse.ArgumentTypeError as e:
        raise argparse.ArgumentTypeError("'%s': %s (give e.g. 1,7,15)" % (text, e))


def main():
    p = m.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("dirs", nargs="+", help="sweep directories")
    p.add_argument("-o", "--outdir", default=".", help="directory of the figures (default: .)")
    p.add_argument("--lambdas", type=lambda_list, default=lambda_list("1,7,15"), metavar="L,L,...",
                   help="lambda of the lines, numbers >= 0 separated by commas (default 1,7,15)")
    p.add_argument("--smooth", type=m.positive, default=2.0, metavar="T",
                   help="eta_I window in tau_c, a number > 0 (default 2; the paper: ~10 over > 100 "
                        "tau_c)")
    a = p.parse_args()
    lambdas = a.lambdas
    m.make_dir(a.outdir)
    pts = points(a.dirs)
    if not pts:
        raise SystemExit("paper_figures.py: no vesicle point with an output file in %s" % a.dirs)
    figs = [
        ("fig01_eta_I_time", ("eta_intrinsic_strip", None), r"$\eta_I$ (strip)", a.smooth,
         "paper fig. 1: $\\eta_I$, window means over %g $\\tau_c$" % a.smooth, False),
        ("fig03_theta_time", ("inclination", None), r"$\Theta$ [rad]", 1.0,
         "paper fig. 3: inclination, 1 $\\tau_c$ means", False),
        ("fig05_A_time", ("asphericity", None), r"$A$", 1.0,
         "paper fig. 5: asphericity, 1 $\\tau_c$ means", False),
        ("fig09_ycm_time", ("center_of_mass", 1), r"$y_{cm}/L_y$", 1.0,
         "paper fig. 9: centre height, 1 $\\tau_c$ means (line: the channel's centre)", True),
    ]
    for name, series, ylabel, width, title, centre in figs:
        print("wrote %s" % time_figure(pts, lambdas, name, series, ylabel, width, a.outdir, title,
                                       centre))
    print("wrote %s" % shape_figure(pts, a.outdir))


if __name__ == "__main__":
    m.guarded(main)
