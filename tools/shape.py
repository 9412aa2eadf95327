#!/usr/bin/python3
"""Average vesicle shape in its eigenframe (the paper's figure 11) and the shape-mode spectrum.

Shape: for every sample of particles/membrane/position after the discard fraction, the centre of
mass is subtracted and the beads are rotated by -Theta, Theta the angle of the main axis of the
gyration tensor to x in (-pi/2, pi/2] (as src/membrane.c).  The radius r(phi) of each sample is
interpolated (periodic, linear in the beads' sorted angles, as src/modes.c) at the centres of
--bins angle bins and averaged over samples.  The figure shows the mean contour and a few
instantaneous ones (grey), in units of R0 with equal aspect; the semi-axes of the mean shape,
a = (r(0) + r(pi))/2 and b = (r(pi/2) + r(-pi/2))/2, and the mean asphericity are printed.

Spectrum: the window means of a_n^2 and b_n^2 (observables/mode_spectrum; r(phi) = R [1 +
sum_n a_n cos(n phi) + b_n sin(n phi)]), <(a_n^2 + b_n^2)/2> with block errors, against the
tensionless theory kT R0 / (pi kappa (n^2 - 1)^2) (kappa from parameters/derived), log-log.

Writes shape.png and spectrum.png.

example:  tools/shape.py run.h5 --instantaneous 8
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402


def unwrap_ring(p, lx):
    """The file's x is unwrapped; should a bond still span more than L_x/2, rejoin the ring."""
    d = np.diff(p[:, 0])
    if lx > 0 and np.any(np.abs(d) > 0.5 * lx):
        p = p.copy()
        d -= lx * np.round(d / lx)
        p[1:, 0] = p[0, 0] + np.cumsum(d)
    return p


def eigenframe(p, lx=0.0):
    """Beads p [N][2] -> (beads in the eigenframe [N][2], Theta, (major, minor) eigenvalues)."""
    p = unwrap_ring(p, lx)
    c = p - p.mean(axis=0)
    gxx, gyy, gxy = (c[:, 0] ** 2).mean(), (c[:, 1] ** 2).mean(), (c[:, 0] * c[:, 1]).mean()
    theta = 0.5 * np.arctan2(2 * gxy, gxx - gyy)
    if theta <= -np.pi / 2:
        theta += np.pi
    tr, root = gxx + gyy, np.hypot(gxx - gyy, 2 * gxy)
    ct, st = np.cos(theta), np.sin(theta)
    q = np.column_stack((ct * c[:, 0] + st * c[:, 1], -st * c[:, 0] + ct * c[:, 1]))
    return q, theta, (0.5 * (tr + root), 0.5 * (tr - root))


def radius_on_grid(q, phib):
    """r(phi) at the angles phib, periodic linear interpolation in the sorted bead angles; and
    whether the contour is star-shaped about the centre (angle monotonic along the ring)."""
    phi = np.arctan2(q[:, 1], q[:, 0])
    r = np.hypot(q[:, 0], q[:, 1])
    order = np.argsort(phi)
    dphi = np.diff(np.unwrap(np.append(phi, phi[0])))
    star = bool(np.all(dphi > 0) or np.all(dphi < 0))
    return np.interp(phib, phi[order], r[order], period=2 * np.pi), star


def shape_figure(run, args, png):
    plt = m.setup_matplotlib()
    pos = run.positions()
    idx = np.flatnonzero(pos.kept)
    if len(idx) == 0:
        raise SystemExit("shape.py: %s: no position samples after the discard fraction" % run.path)
    R0 = run.pnum("vesicle", "radius")
    lx = float(run.cells_x)
    nb = args.bins
    phib = -np.pi + (np.arange(nb) + 0.5) * 2 * np.pi / nb
    rsum = np.zeros(nb)
    r2sum = np.zeros(nb)
    thetas, asph, eig = [], [], []
    nonstar = 0
    chunk = 2048  # samples read at a time (the kept samples are a contiguous tail)
    for c0 in range(0, len(idx), chunk):
        sel = pos.rows[idx[c0:c0 + chunk]]
        block = np.asarray(pos.value[sel[0]:sel[-1] + 1], dtype=float)[sel - sel[0]]
        for p in block:
            q, th, (big, small) = eigenframe(p, lx)
            r, star = radius_on_grid(q, phib)
            nonstar += not star
            rsum += r
            r2sum += r * r
            thetas.append(th)
            eig.append((big, small))
            asph.append(((big - small) / (big + small)) ** 2)
    ns = len(idx)
    rmean = rsum / ns
    rsd = np.sqrt(np.maximum(r2sum / ns - rmean ** 2, 0))

    def rm(angle):
        return float(np.interp(angle, phib, rmean, period=2 * np.pi))

    a = 0.5 * (rm(0.0) + rm(np.pi))
    b = 0.5 * (rm(np.pi / 2) + rm(-np.pi / 2))
    xs, ys = rmean * np.cos(phib), rmean * np.sin(phib)
    area_mean = 0.5 * np.sum(xs * np.roll(ys, -1) - np.roll(xs, -1) * ys)
    # asphericity of the mean contour, from its (uniformly resampled) gyration tensor
    seg = np.hypot(np.diff(np.append(xs, xs[0])), np.diff(np.append(ys, ys[0])))
    mx, my = 0.5 * (xs + np.roll(xs, -1)), 0.5 * (ys + np.roll(ys, -1))
    w = seg / seg.sum()
    cx, cy = (w * mx).sum(), (w * my).sum()
    gxx, gyy = (w * (mx - cx) ** 2).sum(), (w * (my - cy) ** 2).sum()
    gxy = (w * (mx - cx) * (my - cy)).sum()
    root = np.hypot(gxx - gyy, 2 * gxy)
    a_meanshape = (root / (gxx + gyy)) ** 2

    eig = np.array(eig)
    thetas = np.array(thetas)
    s_as = run.series("asphericity")
    A_obs, A_err, _ = m.mean_err(s_as.kept_value())
    A_pos, A_pos_err, _ = m.mean_err(asph)
    th_obs = run.series("inclination")
    same = np.array_equal(th_obs.step[th_obs.kept], pos.step[idx])
    d_th = (np.abs(np.angle(np.exp(2j * (thetas - th_obs.value[th_obs.kept])))) / 2 if same
            else np.array([np.nan]))

    print("shape samples: %d (of %d; positions every %d steps), %d angle bins"
          % (ns, len(pos), int(np.diff(pos.step[:2])[0]) if len(pos) > 1 else 0, nb))
    if nonstar:
        print("warning: %d of %d contours are not star-shaped about their centre; r(phi) is "
              "approximate for them" % (nonstar, ns))
    print("mean shape semi-axes: a = %.4f cells (%.4f R0), b = %.4f cells (%.4f R0), b/a = %.4f, "
          "D = (a-b)/(a+b) = %.4f" % (a, a / R0, b, b / R0, b / a, (a - b) / (a + b)))
    print("mean shape area %.4f (S0 = %.4f), asphericity of the mean shape %.4f"
          % (area_mean, run.pnum("derived", "s0"), a_meanshape))
    print("ellipse semi-axes from <gyration eigenvalues>: sqrt(2 lambda) = %.4f, %.4f"
          % tuple(np.sqrt(2 * eig.mean(axis=0))))
    print("<A> = %s (observables/asphericity, block error)" % m.fmt(A_obs, A_err))
    print("<A> = %s (from the positions)" % m.fmt(A_pos, A_pos_err))
    print("<Theta> = %s rad (from the positions); max |Theta - observables/inclination| = %.2g"
          % (m.fmt(*m.mean_err(thetas)[:2]), np.nanmax(d_th)))

    fig, ax = plt.subplots(figsize=(6.4, 6.2))
    nshow = min(args.instantaneous, ns)
    for j, i in enumerate(np.linspace(0, ns - 1, nshow).round().astype(int) if nshow else []):
        q, _, _ = eigenframe(np.asarray(pos.value[pos.rows[idx[i]]], dtype=float), lx)
        q = np.vstack((q, q[:1])) / R0
        ax.plot(q[:, 0], q[:, 1], "-", color="0.7", lw=0.8,
                label="instantaneous (%d)" % nshow if j == 0 else None)
    ax.fill(np.append(xs + 0, xs[0]) / R0, np.append(ys, ys[0]) / R0, color="C0", alpha=0.08,
            lw=0)
    ax.plot(np.append(xs, xs[0]) / R0, np.append(ys, ys[0]) / R0, "-", color="C0", lw=2.2,
            label="mean over %d samples" % ns)
    # +-1 standard deviation of r(phi), as a band of contours
    for sgn in (-1, 1):
        rr = rmean + sgn * rsd
        ax.plot(np.append(rr * np.cos(phib), rr[0] * np.cos(phib[0])) / R0,
                np.append(rr * np.sin(phib), rr[0] * np.sin(phib[0])) / R0, ":", color="C0",
                lw=0.9, label=r"mean $\pm$ s.d. of $r(\phi)$" if sgn > 0 else None)
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(np.cos(t), np.sin(t), "--", color="C1", lw=0.9,
            label=r"circle of radius $R_0$ (same contour length)")
    ax.plot([-a / R0, a / R0], [0, 0], "-", color="k", lw=0.6)
    ax.plot([0, 0], [-b / R0, b / R0], "-", color="k", lw=0.6)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$x'/R_0$  (main axis)")
    ax.set_ylabel(r"$y'/R_0$")
    ax.set_title("%s\nmean shape in the eigenframe:  $a$ = %.3f $R_0$,  $b$ = %.3f $R_0$,  "
                 r"$\langle A\rangle$ = %s" % (run.short_title(), a / R0, b / R0,
                                               m.fmt(A_obs, A_err).replace("+-", r"$\pm$")),
                 fontsize=9)
    lim = 1.12 * max(np.abs(xs).max(), np.abs(ys).max(), R0) / R0
    ax.set_xlim(-lim * 1.02, lim * 1.02)
    ax.set_ylim(-lim, lim)
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=2, frameon=False)
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)
    print("wrote %s" % png)


def spectrum_figure(run, png):
    plt = m.setup_matplotlib()
    s = run.series("mode_spectrum")
    v = s.kept_value()
    if len(v) == 0:
        raise SystemExit("shape.py: %s: no mode_spectrum samples after discard" % run.path)
    nm = v.shape[1] // 2
    a2, b2 = v[:, :nm], v[:, nm:]
    q = 0.5 * (a2 + b2)
    n = np.arange(nm)
    kT, kappa, R0 = run.kT, run.pnum("derived", "kappa"), run.pnum("vesicle", "radius")
    with np.errstate(divide="ignore"):
        theory = kT * R0 / (np.pi * kappa * (n ** 2 - 1.0) ** 2)
    means = np.array([m.mean_err(q[:, k])[0] for k in n])
    errs = np.array([m.mean_err(q[:, k])[1] for k in n])
    print()
    print("mode spectrum over %d windows (kT = %g, kappa = %.5g, R0 = %g):"
          % (len(v), kT, kappa, R0))
    print("%4s %12s %12s %26s %12s %8s" % ("n", "<a_n^2>", "<b_n^2>", "<(a_n^2+b_n^2)/2>",
                                            "theory", "ratio"))
    for k in n[1:]:
        print("%4d %12.4g %12.4g %26s %12.4g %8.3g"
              % (k, a2[:, k].mean(), b2[:, k].mean(), "%.4g +- %.2g" % (means[k], errs[k]),
                 theory[k] if k >= 2 else np.nan, means[k] / theory[k] if k >= 2 else np.nan))
    fig, ax = plt.subplots(figsize=(6.0, 4.4))
    sel = n >= 2
    m.errorbar(ax, n[sel], means[sel], errs[sel], fmt="o", color="C0", ms=4, capsize=2,
               label=r"measured $\langle (a_n^2+b_n^2)/2\rangle$")
    nt = np.linspace(2, nm - 1, 200)
    ax.plot(nt, kT * R0 / (np.pi * kappa * (nt ** 2 - 1) ** 2), "-", color="C3", lw=1.2,
            label=r"$k_BT R_0/[\pi\kappa (n^2-1)^2]$")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("mode number $n$")
    ax.set_ylabel(r"$\langle (a_n^2+b_n^2)/2\rangle$  (relative amplitudes)")
    ticks = [k for k in (2, 3, 4, 5, 6, 8, 10, 12, 16, 20, 24, 32, 48, 64, 100) if k < nm]
    ax.set_xticks(ticks)
    ax.set_xticklabels([str(k) for k in ticks])
    ax.minorticks_off()
    ax.set_title("%s\nshape fluctuation spectrum, $\\kappa/(k_BT R_0)$ = %g, %d windows"
                 % (run.short_title(), run.pnum("vesicle", "bending"), len(v)), fontsize=9)
    ax.legend(loc="lower left")
    fig.tight_layout()
    fig.savefig(png)
    plt.close(fig)
    print("wrote %s" % png)


def main():
    p = m.parser(__doc__)
    p.add_argument("--bins", type=m.integer(4, 100000), default=180, metavar="N",
                   help="angle bins of r(phi), an integer in [4, 100000] (default 180)")
    p.add_argument("--instantaneous", type=m.integer(0, 1000), default=6, metavar="K",
                   help="instantaneous shapes drawn in grey, an integer in [0, 1000] (default 6; "
                        "0: none)")
    args = p.parse_args()

    def figures(run, out):
        if not run.has_vesicle or "particles/membrane/position" not in run.f:
            raise SystemExit("shape.py: %s has no vesicle (no particles/membrane/position)"
                             % run.path)
        run.header()
        shape_figure(run, args, out("shape.png"))
        spectrum_figure(run, out("spectrum.png"))

    m.each_file(args, figures)


if __name__ == "__main__":
    m.guarded(main)
