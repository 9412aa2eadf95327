#!/usr/bin/python3
"""Mean velocity profile u_x(y) of an mpcves run.

Averages observables/velocity_profile (mass-weighted u_x per cell row, rows at y = j + 1/2) over
the samples after the discard fraction, with block errors per row, and draws it with the nominal
Couette profile u = v_wall (2 y / L_y - 1) (v_wall from parameters/derived wall_velocity with a
vesicle, else parameters/walls velocity).  The right panel shows u - u_nominal (the wall slip).

The bulk slope is fitted as in src/sim.c: per sample, least squares over the rows not within 2 of a
wall, u = C (y - L_y/2) + B (plus A y (L_y - y) with a body force); the ratio C / (2 v_wall / L_y)
is printed as mean +- block error, and the fit of the mean profile.

Writes profile.png.

example:  tools/profile.py run.h5
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402

FIT_SKIP_ROWS = 2  # as src/sim.c


def fit_matrix(ly, curved, skip=FIT_SKIP_ROWS):
    rows = np.arange(skip, ly - skip)
    y = rows + 0.5
    cols = [y - 0.5 * ly, np.ones_like(y)]
    if curved:
        cols.append(y * (ly - y))
    return rows, np.column_stack(cols)


def analyse(run, png):
    plt = m.setup_matplotlib()
    run.header()
    s = run.series("velocity_profile")
    u = s.kept_value()
    if len(u) == 0:
        raise SystemExit("profile.py: %s: no samples after the discard fraction" % run.path)
    ly = run.cells_y
    y = np.arange(ly) + 0.5
    umean = u.mean(axis=0)
    uerr = np.array([m.mean_error(u[:, j])[0] for j in range(ly)])
    vw = run.wall_velocity if run.walls else 0.0
    gd = run.pnum("derived", "gamma_dot", 2 * vw / ly)
    g = run.pnum("solvent", "body_force", 0.0)
    curved = g != 0
    nominal = vw * (2 * y / ly - 1)

    ratio = ratio_err = np.nan
    coef = None
    if run.walls and ly - 2 * FIT_SKIP_ROWS >= (3 if curved else 2):
        rows, X = fit_matrix(ly, curved)
        coefs, *_ = np.linalg.lstsq(X, u[:, rows].T, rcond=None)  # [params][samples]
        coef, *_ = np.linalg.lstsq(X, umean[rows], rcond=None)
        if gd != 0:
            ratio, ratio_err, _ = m.mean_err(coefs[0] / gd)

    print("%d samples; v_wall = %.6g, nominal shear rate 2 v_wall/L_y = %.6g%s"
          % (len(u), vw, gd, ", body force %g" % g if curved else ""))
    print("%8s %14s %12s %12s %12s" % ("y", "<u_x>", "block err", "nominal", "u - nominal"))
    for j in range(ly):
        print("%8.2f %14.6g %12.3g %12.6g %12.3g" % (y[j], umean[j], uerr[j], nominal[j],
                                                     umean[j] - nominal[j]))
    if coef is not None:
        print("bulk fit (rows %d..%d): slope C = %.6g, offset B = %.4g%s"
              % (FIT_SKIP_ROWS, ly - FIT_SKIP_ROWS - 1, coef[0], coef[1],
                 ", curvature A = %.4g" % coef[2] if curved else ""))
    if np.isfinite(ratio):
        print("bulk slope ratio C / (2 v_wall/L_y) = %s  (slip %.2f%%)"
              % (m.fmt(ratio, ratio_err, 3), 100 * (1 - ratio)))
    else:
        print("bulk slope ratio: n/a (no moving walls)")
    if curved and coef is not None and coef[2] != 0:
        print("Poiseuille viscosity from the mean profile: rho g / (2 A) = %.5g (formula %.5g)"
              % (run.pnum("solvent", "density") * g / (2 * coef[2]),
                 run.pnum("derived", "eta_formula")))

    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9.0, 4.6), sharey=True,
                                  gridspec_kw={"width_ratios": [1.25, 1]})
    m.errorbar(ax, umean, y, xerr=uerr, fmt="o", color="C0", ms=4, capsize=2,
               label="measured (block errors)")
    yy = np.linspace(0, ly, 200)
    if run.walls:
        ax.plot(vw * (2 * yy / ly - 1), yy, "-", color="k", lw=1.0,
                label=r"nominal $v_w(2y/L_y-1)$, $v_w$ = %.4g" % vw)
    if coef is not None:
        yb = np.linspace(FIT_SKIP_ROWS + 0.5, ly - FIT_SKIP_ROWS - 0.5, 100)
        fb = coef[0] * (yb - 0.5 * ly) + coef[1] + (coef[2] * yb * (ly - yb) if curved else 0)
        lab = "bulk fit" + (", slope ratio %s" % m.fmt(ratio, ratio_err, 2).replace("+-", r"$\pm$")
                            if np.isfinite(ratio) else "")
        ax.plot(fb, yb, "--", color="C3", lw=1.2, label=lab)
    if run.has_vesicle:
        yc, yc_err, _ = m.mean_err(run.series("center_of_mass", 1).kept_value())
        for a in (ax, ax2):
            a.axhline(yc, color="C2", ls=":", lw=1.0,
                      label=r"vesicle $\langle y_{cm}\rangle$" if a is ax else None)
    for a in (ax, ax2):
        a.axhline(0, color="0.3", lw=2.5, label="walls" if a is ax and run.walls else None)
        a.axhline(ly, color="0.3", lw=2.5)
    ax.set_ylim(-0.02 * ly, 1.02 * ly)
    ax.set_xlabel(r"$u_x$  [$a/t$]")
    ax.set_ylabel(r"$y$  [$a$]")
    ax.legend(loc="best", fontsize=7.5)
    ax.set_title(run.short_title() + "\n%d samples after discard" % len(u), fontsize=9)

    m.errorbar(ax2, umean - nominal, y, xerr=uerr, fmt="o", color="C0", ms=4, capsize=2)
    if coef is not None:
        ax2.plot(fb - vw * (2 * yb / ly - 1), yb, "--", color="C3", lw=1.2)
    ax2.axvline(0, color="k", lw=1.0)
    from matplotlib.ticker import MaxNLocator
    ax2.xaxis.set_major_locator(MaxNLocator(5))
    ax2.set_xlabel(r"$u_x - v_w(2y/L_y-1)$  [$a/t$]")
    ax2.set_title("deviation from the nominal profile", fontsize=9)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)
    print("wrote %s" % png)


def main():
    p = m.parser(__doc__)
    args = p.parse_args()
    m.each_file(args, lambda run, out: analyse(run, out("profile.png")))


if __name__ == "__main__":
    m.guarded(main)
