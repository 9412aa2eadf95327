#!/usr/bin/python3
"""Mean flow field of an mpcves run, from its flow-field file (run with --set run.fields_every=N).

The fields file RUN.fields.h5, next to the output RUN.h5, holds fields/step, fields/time [T] and
fields/density, velocity_x, velocity_y [T][cells_x][cells_y] (x the slow index; cell (i, j) covers
x in [i, i+1), y in [j, j+1)); each slice is the mean over the run.fields_every steps before it:
particles per cell and the mass-weighted velocity.  With a vesicle also density_inner,
velocity_x_inner, velocity_y_inner (the inner fluid alone).  Give RUN.h5 (the fields file is found
next to it) or RUN.fields.h5 (then RUN.h5 is read for the parameters and the membrane).

The slices whose whole window lies after the discard point (step - fields_every >= discard * steps)
are averaged: the density plainly, the velocities weighted by each slice's mass in the cell (its
density, with the inner particles counted at their mass lambda), so that the mean is the
mass-weighted mean over the whole kept period.  Cells never visited (the inner fluid outside the
vesicle) are left blank.

fields.png: the mean u_x(x, y) as a colour map, with arrows of the velocity relative to the nominal
Couette flow, u - (v_wall (2y/L_y - 1), 0), averaged over blocks of cells so that the arrows stay
readable (v_wall from parameters/derived wall_velocity with a vesicle, else parameters/walls
velocity).  With a vesicle the membrane at its last sample is drawn (wrapped into the box), and, if
the file has it, a second panel shows the mean inner-fluid density.

fields_profile.png: the x-averaged (mass-weighted) u_x(y) with the standard error over the slices,
against the nominal Couette profile, and its deviation from it.

Printed: the mean density, the bulk slope du_x/dy (least squares over the rows not within 2 of a
wall, as src/sim.c and profile.py; per slice, mean +- standard error) against 2 v_wall / L_y, and
the largest |u_y| of the mean field.  As a cross-check, the x-averaged u_x is compared with the mean
of observables/velocity_profile over the same steps (that mean weights each sample equally, the
fields weight by mass, so the two differ by a small fraction of the noise).

example:  tools/fields.py run.h5 -o plots/
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402  (sets HDF5_USE_FILE_LOCKING=FALSE before importing h5py)
import numpy as np  # noqa: E402
from shape import unwrap_ring  # noqa: E402

FIT_SKIP_ROWS = 2  # rows next to each wall left out of the bulk fit, as src/sim.c and profile.py
FIELD_SUFFIX = ".fields.h5"
FIELDS_FILE = "a fields file RUN.fields.h5 (mpcves run --set run.fields_every=N)"


def file_pair(path):
    """(output file, fields file) for either of them given, as fields_path() in src/fields.c."""
    if path.endswith(FIELD_SUFFIX):
        main = path[:-len(FIELD_SUFFIX)] + ".h5"
        if not os.path.exists(path):
            raise SystemExit("fields.py: %s: no such file" % path)
        if not os.path.exists(main):
            raise SystemExit("fields.py: %s: the output file %s (parameters, membrane) is missing"
                             % (path, main))
        return main, path
    if not os.path.exists(path):
        raise SystemExit("fields.py: %s: no such file" % path)
    stem = path[:-3] if path.endswith(".h5") and len(path) > 3 else path
    return path, stem + FIELD_SUFFIX


class Fields:
    """The slices of a fields file after the discard point, and their weighted means."""

    NAMES = ("density", "velocity_x", "velocity_y")

    def __init__(self, run, path):
        self.path = path
        with m.open_h5(path, FIELDS_FILE) as f:
            g = f.get("fields")
            if g is None or "step" not in g or "density" not in g:
                raise SystemExit("%s: not an mpcves fields file (no fields/step, fields/density)"
                                 % path)

            def ds(name):  # fields/<name>, or fields/<name>/value
                d = g[name]
                return d["value"] if isinstance(d, m.h5py.Group) else d

            names = [k + s for s in ("", "_inner") for k in self.NAMES]
            names = [k for k in names if k in g]
            self.inner = "density_inner" in g
            n = min([len(g["step"]), len(g["time"])] + [ds(k).shape[0] for k in names])
            step = np.asarray(g["step"][:n])
            rows = m.monotonic_rows(step)
            self.all_steps = step[rows]
            lx, ly = run.cells_x, run.cells_y
            if ds("density").shape[1:] != (lx, ly):
                raise SystemExit("%s: fields of shape %s, but the box of %s is %d x %d"
                                 % (path, ds("density").shape[1:], run.path, lx, ly))
            every = run.pnum("run", "fields_every")
            if not (np.isfinite(every) and every > 0):
                every = float(np.diff(self.all_steps[:2])[0]) if len(rows) > 1 else \
                    float(self.all_steps[0]) if len(rows) else 0.0
            self.every = every
            keep = self.all_steps - every >= run.discard_step() - 1e-9
            if not keep.any():
                print("warning: %s: no slice lies wholly after the discard point (step %g); using "
                      "the slices that end after it" % (path, run.discard_step()), file=sys.stderr)
                keep = run.kept_mask(self.all_steps)
            if not keep.any():
                raise SystemExit("fields.py: %s: no field slices after the discard fraction" % path)
            sel = rows[keep]
            self.step = step[sel]
            self.time = np.asarray(g["time"][:n])[sel]
            # read only the rows from the first kept slice on (files can be large)
            self.data = {k: np.asarray(ds(k)[sel[0]:sel[-1] + 1], dtype=float)[sel - sel[0]]
                         for k in names}
        self.n_all, self.n = len(rows), len(sel)
        lam = run.pnum("vesicle", "viscosity_contrast", 1.0) if self.inner else 1.0
        rho = self.data["density"]
        # mass per cell and slice (outer particles have mass 1, inner ones lambda)
        self.mass = rho + (lam - 1.0) * self.data["density_inner"] if self.inner else rho
        self.density = rho.mean(axis=0)
        self.ux, self.uy = self.weighted("velocity_x", self.mass), self.weighted("velocity_y",
                                                                                 self.mass)
        if self.inner:
            self.density_inner = self.data["density_inner"].mean(axis=0)

    def weighted(self, name, w):
        """Mass-weighted mean over the slices; NaN where no mass was ever seen."""
        sw = w.sum(axis=0)
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(sw > 0, (w * self.data[name]).sum(axis=0) / sw, np.nan)

    def row_profiles(self):
        """x-averaged, mass-weighted u_x(y): per slice [K][L_y] and over all slices [L_y]."""
        w, u = self.mass, self.data["velocity_x"]
        with np.errstate(invalid="ignore", divide="ignore"):
            per = (w * u).sum(axis=1) / w.sum(axis=1)
            tot = (w * u).sum(axis=(0, 1)) / w.sum(axis=(0, 1))
        return per, tot

    def describe(self):
        return ("%d of %d slices (steps %d..%d, each the mean over %d steps)"
                % (self.n, self.n_all, self.step[0] - self.every + 1, self.step[-1], self.every))


def block_mean(values, weights, sx, sy):
    """Weighted means over blocks of sx x sy cells ([X][Y] -> [ceil(X/sx)][ceil(Y/sy)]), with the
    block centres."""
    lx, ly = values.shape
    ix, iy = np.arange(0, lx, sx), np.arange(0, ly, sy)
    w = np.where(np.isfinite(values), weights, 0.0)
    v = np.nan_to_num(values)
    sw = np.add.reduceat(np.add.reduceat(w, ix, axis=0), iy, axis=1)
    sv = np.add.reduceat(np.add.reduceat(w * v, ix, axis=0), iy, axis=1)
    cx = 0.5 * (ix + np.minimum(ix + sx, lx))
    cy = 0.5 * (iy + np.minimum(iy + sy, ly))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(sw > 0, sv / sw, np.nan), cx, cy


def block_size(n, s):
    """A block of about s cells that divides n (no partial block at the edge), or s itself."""
    cands = [d for d in range(max(1, int(0.67 * s)), int(1.5 * s) + 1) if n % d == 0]
    return min(cands, key=lambda d: (abs(d - s), -d)) if cands else s


def nice_round(v):
    """A round number (1, 2 or 5 times a power of ten) near v > 0."""
    e = np.floor(np.log10(v))
    f = v / 10 ** e
    return (1 if f < 1.5 else 2 if f < 3.5 else 5 if f < 7.5 else 10) * 10 ** e


def fit_slope(ly, u, curved):
    """Least squares over the rows not within FIT_SKIP_ROWS of a wall: u = C (y - L_y/2) + B
    (+ A y (L_y - y) with a body force); u is [L_y] or [K][L_y].  Returns the coefficients."""
    rows = np.arange(FIT_SKIP_ROWS, ly - FIT_SKIP_ROWS)
    y = rows + 0.5
    cols = [y - 0.5 * ly, np.ones_like(y)] + ([y * (ly - y)] if curved else [])
    X = np.column_stack(cols)
    if len(rows) < X.shape[1]:
        return None
    coef, *_ = np.linalg.lstsq(X, np.asarray(u)[..., rows].T, rcond=None)
    return coef


def membrane(run, lx):
    """(beads [N+1][2] of the last membrane sample, closed, centre x in [0, L_x), its step), or
    None."""
    if not run.has_vesicle or "particles/membrane/position" not in run.f:
        return None
    pos = run.positions()
    if len(pos) == 0:
        return None
    p = unwrap_ring(np.asarray(pos.value[pos.rows[-1]], dtype=float), lx)
    p[:, 0] -= lx * np.floor(p[:, 0].mean() / lx)
    return np.vstack((p, p[:1])), int(pos.step[-1])


def draw_membrane(ax, ring, lx):
    """The ring and its periodic images at -+ L_x (the axes clip them to the box)."""
    for dx in (0.0, -lx, lx):
        x = ring[:, 0] + dx
        if x.max() < 0 or x.min() > lx:
            continue
        ax.plot(x, ring[:, 1], "-", color="w", lw=3.0, zorder=4)
        ax.plot(x, ring[:, 1], "-", color="k", lw=1.3, zorder=5)


def map_axes(fig_w, map_w, map_h, tops):
    """A figure with len(tops) maps of map_w x map_h inches stacked, each with its colour bar;
    tops[k]: the space for the title above map k (inches).  Returns (fig, [(ax, cax)])."""
    plt = m.setup_matplotlib()
    left, bottom, gap, cbw = 0.75, 0.55, 0.12, 0.16
    fig_h = sum(t + map_h + bottom for t in tops) + 0.1
    fig = plt.figure(figsize=(fig_w, fig_h))
    out, y = [], fig_h - 0.1
    for t in tops:
        y -= t + map_h
        ax = fig.add_axes([left / fig_w, y / fig_h, map_w / fig_w, map_h / fig_h])
        cax = fig.add_axes([(left + map_w + gap) / fig_w, y / fig_h, cbw / fig_w, map_h / fig_h])
        cax.grid(False)
        out.append((ax, cax))
        y -= bottom
    return fig, out


def field_figure(run, fl, vw, ring, png):
    plt = m.setup_matplotlib()
    lx, ly = run.cells_x, run.cells_y
    map_w = 8.0 if lx <= 4 * ly else 9.0
    map_h = map_w * ly / lx
    if map_h > 6.0:  # a tall box: limit the height instead
        map_h, map_w = 6.0, 6.0 * lx / ly
    cell = map_w / lx  # inches per cell
    fig, axs = map_axes(map_w + 1.95, map_w, map_h, [0.72] + ([0.32] if fl.inner else []))
    xe, ye = np.arange(lx + 1), np.arange(ly + 1)

    for ax, _ in axs:
        ax.grid(False)  # before pcolormesh
        ax.set_xlim(0, lx)
        ax.set_ylim(0, ly)
        ax.set_aspect("equal")
        ax.set_xlabel(r"$x$  [$a$]")
        ax.set_ylabel(r"$y$  [$a$]")
        if run.walls:
            for yw in (0, ly):
                ax.axhline(yw, color="0.25", lw=3, clip_on=False, zorder=6)

    # u_x colour map, symmetric about 0
    ax, cax = axs[0]
    vmax = max(abs(vw), np.nanmax(np.abs(fl.ux)))
    im = ax.pcolormesh(xe, ye, fl.ux.T, cmap="RdBu_r", vmin=-vmax, vmax=vmax, shading="flat",
                       rasterized=True)
    fig.colorbar(im, cax=cax).set_label(r"$\langle u_x\rangle$  [$a/t$]")
    # arrows: u - nominal Couette, averaged over s x s cells, about 0.4 inch apart
    s = max(1, int(np.ceil(0.4 / cell - 1e-9)))
    sx, sy = block_size(lx, s), block_size(ly, s)
    yc = np.arange(ly) + 0.5
    wsum = fl.mass.sum(axis=0)
    bu, cx, cy = block_mean(fl.ux - vw * (2 * yc / ly - 1)[None, :], wsum, sx, sy)
    bv, _, _ = block_mean(fl.uy, wsum, sx, sy)
    mag = np.hypot(bu, bv)
    ref = np.nanpercentile(mag, 90) if np.isfinite(mag).any() else 0.0
    key_txt = ""
    if ref > 0:
        X, Y = np.meshgrid(cx, cy, indexing="ij")
        scale = ref / (0.8 * min(sx, sy))  # velocity per cell of arrow
        q = ax.quiver(X, Y, bu, bv, angles="xy", scale_units="xy", scale=scale,
                      color="k", width=0.0025, headwidth=4, headlength=4.5, headaxislength=4,
                      pivot="mid", zorder=3)
        key = nice_round(ref)
        # below the x axis, right-aligned (under the last tick labels' row)
        ax.quiverkey(q, 1.0 - 0.4 * key / scale / lx, -0.36 / map_h, key,
                     "arrow scale: %g $a/t$" % key, labelpos="W", coordinates="axes",
                     fontproperties={"size": 8.5})
    sub = (r"colour: mean $u_x$;  arrows: $\mathbf{u}-\mathbf{u}_{\rm C}$, "
           r"$\mathbf{u}_{\rm C} = (v_w(2y/L_y-1),\,0)$, $v_w$ = %.4g" % vw)
    if sx * sy > 1:
        sub += ", mean over %d x %d cells" % (sx, sy)
    if ring is not None:
        draw_membrane(ax, ring[0], lx)
        sub += ";  line: membrane at step %d" % ring[1]
    ax.set_title("%s\n%s\n%s" % (run.short_title(), fl.describe(), sub), fontsize=8.5,
                 loc="left")

    if fl.inner:
        ax2, cax2 = axs[1]
        d = np.where(fl.density_inner > 0, fl.density_inner, np.nan)
        top = max(np.nanmax(d) if np.isfinite(d).any() else 0.0,
                  run.pnum("solvent", "density", 1.0))
        im2 = ax2.pcolormesh(xe, ye, d.T, cmap="viridis", vmin=0, vmax=top, shading="flat",
                             rasterized=True)
        ax2.set_facecolor("0.92")
        fig.colorbar(im2, cax=cax2).set_label(r"particles per cell  [$a^{-2}$]")
        if ring is not None:
            draw_membrane(ax2, ring[0], lx)
        ax2.set_title(r"mean inner-fluid density ($\lambda$ = %g), $\langle N_{\rm in}\rangle$ "
                      r"= %.1f;  grey: no inner particle"
                      % (run.pnum("vesicle", "viscosity_contrast"), np.nansum(d)),
                      fontsize=8.5, loc="left")
    fig.savefig(png, bbox_inches="tight", pad_inches=0.08)
    plt.close(fig)
    print("wrote %s" % png)


def profile_figure(run, fl, vw, tot, err, coef, ratio_txt, curved, png):
    plt = m.setup_matplotlib()
    from matplotlib.ticker import MaxNLocator
    ly = run.cells_y
    y = np.arange(ly) + 0.5
    nominal = vw * (2 * y / ly - 1)
    fig, (ax, ax2) = plt.subplots(1, 2, figsize=(9.0, 4.6), sharey=True,
                                  gridspec_kw={"width_ratios": [1.25, 1]})
    m.errorbar(ax, tot, y, xerr=err, fmt="o", color="C0", ms=4, capsize=2,
               label=r"fields, $x$-averaged (s.e. over %d slices)" % fl.n)
    yy = np.linspace(0, ly, 200)
    if run.walls:
        ax.plot(vw * (2 * yy / ly - 1), yy, "-", color="k", lw=1.0,
                label=r"Couette $v_w(2y/L_y-1)$, $v_w$ = %.4g" % vw)
    if coef is not None:
        yb = np.linspace(FIT_SKIP_ROWS + 0.5, ly - FIT_SKIP_ROWS - 0.5, 100)
        fb = coef[0] * (yb - 0.5 * ly) + coef[1] + (coef[2] * yb * (ly - yb) if curved else 0)
        ax.plot(fb, yb, "--", color="C3", lw=1.2, label="bulk fit" + ratio_txt)
        ax2.plot(fb - vw * (2 * yb / ly - 1), yb, "--", color="C3", lw=1.2)
    for a in (ax, ax2):
        a.axhline(0, color="0.3", lw=2.5, label="walls" if a is ax and run.walls else None)
        a.axhline(ly, color="0.3", lw=2.5)
    ax.set_ylim(-0.02 * ly, 1.02 * ly)
    ax.set_xlabel(r"$\langle u_x\rangle_x$  [$a/t$]")
    ax.set_ylabel(r"$y$  [$a$]")
    ax.legend(loc="upper left", fontsize=7.5)
    ax.set_title("%s\n%s" % (run.short_title(), fl.describe()), fontsize=8.5, loc="left")
    m.errorbar(ax2, tot - nominal, y, xerr=err, fmt="o", color="C0", ms=4, capsize=2)
    ax2.axvline(0, color="k", lw=1.0)
    ax2.xaxis.set_major_locator(MaxNLocator(5))
    ax2.set_xlabel(r"$\langle u_x\rangle_x - v_w(2y/L_y-1)$  [$a/t$]")
    ax2.set_title("deviation from the Couette profile", fontsize=9)
    fig.tight_layout()
    fig.savefig(png, bbox_inches="tight", pad_inches=0.08)
    plt.close(fig)
    print("wrote %s" % png)


def analyse(path, args, multi):
    main_path, fields_path = file_pair(path)
    with m.Run(main_path, args.discard) as run:
        if not os.path.exists(fields_path):
            raise SystemExit("fields.py: %s: no fields file %s (run mpcves with --set "
                             "run.fields_every=N, a multiple of run.sample_every)"
                             % (path, fields_path))
        m.check_file(fields_path, FIELDS_FILE)  # before the header: a FIFO, a directory
        run.header()
        fl = Fields(run, fields_path)
        lx, ly = run.cells_x, run.cells_y
        vw = run.wall_velocity if run.walls else 0.0
        gd = 2 * vw / ly
        g = run.pnum("solvent", "body_force", 0.0)
        curved = np.isfinite(g) and g != 0
        print("fields: %s: %s" % (fields_path, fl.describe()))

        # density
        nominal_n = run.pnum("solvent", "density")
        npart = run.pnum("derived", "particles")
        print("mean density %.5g particles/cell (min %.4g, max %.4g over the cells); N/(L_x L_y) "
              "= %.5g, solvent density n = %g"
              % (fl.density.mean(), fl.density.min(), fl.density.max(), npart / (lx * ly),
                 nominal_n))
        if fl.inner:
            print("inner fluid: <N_in> = %.1f particles (sum of density_inner), in %d cells"
                  % (fl.density_inner.sum(), int((fl.density_inner > 0).sum())))

        # x-averaged profile and its bulk slope
        per, tot = fl.row_profiles()
        err = np.array([m.mean_err(per[:, j])[1] for j in range(ly)]) if fl.n > 1 else \
            np.zeros(ly)
        coef = fit_slope(ly, tot, curved) if run.walls else None
        slopes = fit_slope(ly, per, curved) if coef is not None else None
        ratio_txt = ""
        if coef is not None:
            c, c_err, _ = m.mean_err(slopes[0])
            print("bulk slope du_x/dy (rows %d..%d, %s) = %s per slice, %.6g from the mean "
                  "profile; 2 v_wall/L_y = %.6g"
                  % (FIT_SKIP_ROWS, ly - FIT_SKIP_ROWS - 1,
                     "with curvature" if curved else "linear", m.fmt(c, c_err, 3), coef[0], gd))
            if gd != 0:
                r, r_err, _ = m.mean_err(slopes[0] / gd)
                print("slope ratio (du_x/dy) / (2 v_wall/L_y) = %s  (slip %.2f%%)"
                      % (m.fmt(r, r_err, 3), 100 * (1 - r)))
                ratio_txt = ", slope / $(2v_w/L_y)$ = %s" % m.fmt(r, r_err, 2).replace(
                    "+-", r"$\pm$")
        else:
            print("bulk slope: n/a (%s)" % ("no walls" if not run.walls else "too few rows"))
        if run.has("velocity_profile"):  # cross-check against the sampled row profile
            s = run.series("velocity_profile")
            inwin = (s.step > fl.step[0] - fl.every) & (s.step <= fl.step[-1])
            if inwin.any():
                d = np.abs(s.value[inwin].mean(axis=0) - tot)
                print("x-averaged u_x against observables/velocity_profile over the same %d "
                      "samples: max |difference| %.2g" % (int(inwin.sum()), np.nanmax(d)))

        # u_y
        k = np.nanargmax(np.abs(fl.uy))
        i, j = np.unravel_index(k, fl.uy.shape)
        print("max |u_y| of the mean field = %.4g at cell (%d, %d)%s; rms u_y = %.3g"
              % (abs(fl.uy[i, j]), i, j, " = %.3g v_wall" % (abs(fl.uy[i, j]) / abs(vw))
                 if vw else "", np.sqrt(np.nanmean(fl.uy ** 2))))

        ring = membrane(run, float(lx))
        field_figure(run, fl, vw, ring, m.out_path(args, main_path, "fields.png", multi))
        profile_figure(run, fl, vw, tot, err, coef, ratio_txt, curved,
                       m.out_path(args, main_path, "fields_profile.png", multi))


def main():
    p = m.parser(__doc__)
    args = p.parse_args()
    for path in args.files:
        analyse(path, args, len(args.files) > 1)
        if len(args.files) > 1:
            print()


if __name__ == "__main__":
    m.guarded(main)
