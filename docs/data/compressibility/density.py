#!/usr/bin/python3
"""How the flow redistributes the solvent around a vesicle, and what that does to eta_I.
Reads OUTPUT.fields.h5 (run.fields_every) and OUTPUT.h5 of one vesicle run and averages the field
slices that end after step FROM. It prints
  * the outer solvent's mean density in rings r about the vesicle's centre (cells that hold no inner
    particles) and in the columns outside the default strip (|dx| >= HALF cells), and the inner
    fluid's in the cells that hold no outer particles;
  * the outer particles in the strip's columns and outside them, against n times their area;
  * the far fluid's missing stress against eta_out 2E, d eta/dn * sum over the cells outside the strip
    of (n_cell - n) * 2E_cell (2E = du_x/dy + du_y/dx from the same fields; also with the mean shear
    rate in place of 2E), and the same over every cell without inner particles with 2E - gamma_dot:
    the first is the wall stress's eta_I minus the strip's that the compression predicts, the last
    how far the compression moves the wall stress; all in units of eta_out gamma_dot S0 (from the
    output's parameters/derived).
d eta/dn = eta_out * DLN, DLN = d ln eta / dn: by default 1 / (n - 1.4), the slope of AT+a's
collision viscosity m (n - 1.4) / (24 dt); two references at n and n - 0.5 measure it.
A vesicle off the centre line drifts along x, and a lab-frame mean then smears it: --comoving takes
each slice about the vesicle's centre at its end (run.fields_every = sample_every, short slices)
and averages the slices' rings and columns; it gives the far fluid's stress with the mean shear
rate only (one short slice's 2E is noise).
usage: density.py [--comoving] OUTPUT FROM HALF [DLN]   (OUTPUT without .h5)"""
import sys, h5py, numpy as np


RINGS = ((5, 7), (7, 9), (9, 11), (11, 14), (14, 18), (18, 25))


def comoving(out, start, half, run, n0, dln, unit, gamma, eta):
    """The slices one by one, each about the vesicle's centre at its end."""
    f = h5py.File(out + ".fields.h5", "r")["fields"]
    steps = f["step"][:]
    com = run["observables/center_of_mass"]
    cstep, cval = com["step"][:], com["value"][:]
    sums, cells, far, used = np.zeros(len(RINGS)), np.zeros(len(RINGS)), [], 0
    for t in np.nonzero(steps > start)[0]:
        k = np.searchsorted(cstep, steps[t])
        if k >= len(cstep) or cstep[k] != steps[t]:
            continue  # no centre sampled at this slice's end
        inner = f["density_inner"][t]
        outer = f["density"][t] - inner
        lx, ly = outer.shape
        cx, cy = cval[k, 0] % lx, cval[k, 1]
        X, Y = np.meshgrid(np.arange(lx) + 0.5, np.arange(ly) + 0.5, indexing="ij")
        dx = (X - cx + lx / 2) % lx - lx / 2
        r = np.hypot(dx, Y - cy)
        pure = inner < 1e-3 * n0
        for i, (lo, hi) in enumerate(RINGS):
            sel = (r >= lo) & (r < hi) & pure
            sums[i] += outer[sel].sum()
            cells[i] += sel.sum()
        strip = np.abs(dx) < half
        far.append(outer[~strip].sum() - n0 * (~strip).sum())
        used += 1
    if not used:
        raise SystemExit("%s: no slice after step %d has a centre sample at its end" % (out, start))
    far = np.array(far)
    print("%s: %d slices after step %d, each about the vesicle's centre (comoving)" % (out, used, start))
    print("| where | outer density |")
    print("|---|---|")
    for i, (lo, hi) in enumerate(RINGS):
        print("| r = %g-%g | %.3f |" % (lo, hi, sums[i] / cells[i]))
    # the slices are correlated: the error from 8 blocks of them (none below 16 slices)
    err = float("nan")
    if len(far) >= 16:
        b = far[:len(far) // 8 * 8].reshape(8, -1).mean(axis=1)
        err = b.std(ddof=1) / np.sqrt(8)
    print("outer particles outside |dx| < %g: %+.0f +- %.0f against n times their area" % (half, far.mean(), err))
    print("far fluid's missing stress (wall - strip), with the mean shear rate: %.3f +- %.3f" % (
        eta * dln * gamma * far.mean() / unit, eta * dln * gamma * err / unit))


def main():
    args = sys.argv[1:]
    moving = "--comoving" in args
    if moving:
        args.remove("--comoving")
    if len(args) not in (3, 4):
        raise SystemExit(__doc__)
    sys.argv[1:] = args
    out, start, half = sys.argv[1], int(sys.argv[2]), float(sys.argv[3])
    run = h5py.File(out + ".h5", "r")
    derived = run["parameters/derived"].attrs
    eta, gamma, s0 = derived["eta_out"], derived["gamma_dot"], derived["s0"]
    n0 = float(run["parameters/solvent"].attrs["density"])
    dln = float(sys.argv[4]) if len(sys.argv) == 5 else 1 / (n0 - 1.4)
    unit = eta * gamma * s0
    if moving:
        return comoving(out, start, half, run, n0, dln, unit, gamma, eta)
    f = h5py.File(out + ".fields.h5", "r")["fields"]
    keep = f["step"][:] > start
    if not keep.any():
        raise SystemExit("%s.fields.h5: no slice ends after step %d" % (out, start))
    total = f["density"][keep].mean(axis=0)          # [x][y]: particles per cell, both species
    inner = f["density_inner"][keep].mean(axis=0)
    outer = total - inner
    ux, uy = f["velocity_x"][keep].mean(axis=0), f["velocity_y"][keep].mean(axis=0)
    lx, ly = outer.shape
    com = run["observables/center_of_mass"]
    cm = com["value"][:][com["step"][:] > start]
    cx, cy = cm[:, 0].mean() % lx, cm[:, 1].mean()
    print("%s: %d slices after step %d; vesicle centre (%.2f, %.2f), x spread %.2f cells; "
          "n = %g, d ln eta/dn = %.3f, eta_out gamma_dot S0 = %.1f" % (
              out, keep.sum(), start, cx, cy, cm[:, 0].std(), n0, dln, unit))
    X, Y = np.meshgrid(np.arange(lx) + 0.5, np.arange(ly) + 0.5, indexing="ij")
    dx = (X - cx + lx / 2) % lx - lx / 2
    r = np.hypot(dx, Y - cy)
    pure_out, pure_in = inner < 1e-3 * n0, outer < 1e-3 * n0
    strip = np.abs(dx) < half
    print("| where | cells | outer density |")
    print("|---|---|---|")
    for lo, hi in RINGS:
        s = (r >= lo) & (r < hi) & pure_out
        print("| r = %g-%g | %d | %.3f |" % (lo, hi, s.sum(), outer[s].mean()))
    print("| \\|dx\\| >= %g | %d | %.4f |" % (half, (~strip).sum(), outer[~strip].mean()))
    if pure_in.any():
        print("inner fluid (cells without outer particles, %d): %.3f" % (pure_in.sum(), inner[pure_in].mean()))
    area_ring = (inner > 0.5 * n0).sum()
    print("outer particles: strip %+.0f, outside %+.0f against n times their area (the ring's "
          "about %d cells taken out of the strip's)" % (
              outer[strip].sum() - n0 * (strip.sum() - area_ring),
              outer[~strip].sum() - n0 * (~strip).sum(), area_ring))
    two_e = np.gradient(ux, axis=1) + (np.roll(uy, -1, axis=0) - np.roll(uy, 1, axis=0)) / 2
    slope = eta * dln
    d = outer - n0
    far = (slope * d * two_e)[~strip].sum() / unit
    far_mean = (slope * d * gamma)[~strip].sum() / unit
    wall = (slope * d * (two_e - gamma))[pure_out].sum() / unit
    print("far fluid's missing stress (wall - strip): %.3f (with the field's 2E), %.3f (with the "
          "mean shear rate); the wall stress's own shift: %.3f" % (far, far_mean, wall))


if __name__ == "__main__":
    main()
