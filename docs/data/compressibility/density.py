#!/usr/bin/python3
"""How the flow redistributes the solvent around a vesicle, and what that does to eta_I.
Reads OUTPUT.fields.h5 (run.fields_every) and OUTPUT.h5 of one vesicle run, averages the field slices
that end after step FROM, and prints the outer solvent's density against the distance |dx| from the
vesicle's centre (column means, wall to wall), its excess inside a strip of half-width HALF and
the deficit outside it, and the stress that deficit takes from the far fluid against eta_out 2E:
  d eta / d n = eta_out * DLN   (DLN = d ln eta / d n; default 1 / (n - 1.4), the slope of AT+a's
  collision viscosity m (n - 1.4) / (24 dt); two references at n and n - 0.5 measure it)
  far stress change = sum over the cells outside the strip of d eta/d n * (n_cell - n) * 2 E_cell,
where 2E = du_x/dy + du_y/dx from the same fields, in units of eta_out gamma_dot S0, so that it
reads as the wall stress's eta_I minus the strip's.
usage: density.py OUTPUT FROM HALF ETA_OUT [N [DLN]]   (OUTPUT without .h5; N the scene's density, 10)"""
import sys, h5py, numpy as np

def main():
    if len(sys.argv) not in (5, 6, 7):
        raise SystemExit(__doc__)
    out, start, half, eta = sys.argv[1], int(sys.argv[2]), float(sys.argv[3]), float(sys.argv[4])
    n0 = float(sys.argv[5]) if len(sys.argv) >= 6 else 10.0
    dln = float(sys.argv[6]) if len(sys.argv) == 7 else 1 / (n0 - 1.4)
    f = h5py.File(out + ".fields.h5", "r")["fields"]
    keep = f["step"][:] > start
    if not keep.any():
        raise SystemExit("%s.fields.h5: no slice ends after step %d" % (out, start))
    rho = f["density"][keep].mean(axis=0)            # [x][y], outer particles per cell
    rho_in = f["density_inner"][keep].mean(axis=0)
    ux, uy = f["velocity_x"][keep].mean(axis=0), f["velocity_y"][keep].mean(axis=0)
    lx, ly = rho.shape
    o = h5py.File(out + ".h5", "r")["observables"]
    s = o["center_of_mass"]["step"][:]
    cm = o["center_of_mass"]["value"][:][s > start]
    cx, drift = cm[:, 0].mean() % lx, cm[:, 0].std()
    print("%s: %d slices after step %d; vesicle centre x = %.2f (spread %.2f cells), y = %.2f" % (
        out, keep.sum(), start, cx, drift, cm[:, 1].mean()))
    dx = (np.arange(lx) + 0.5 - cx + lx / 2) % lx - lx / 2
    vesicle_cols = np.abs(dx) < half
    # wall velocities from the profile's ends give the nominal shear rate
    gamma = (ux[:, -1].mean() - ux[:, 0].mean()) / (ly - 1)
    print("shear rate of the mean field (rows 1/2 .. L_y - 1/2): %.6g" % gamma)
    print("| \\|dx\\| [cells] | outer density (column mean, outer cells only) |")
    print("|---|---|")
    outer_cells = rho_in < 1e-3 * n0
    for lo, hi in ((0, 10), (10, 15), (15, 20), (20, 30), (30, 40), (40, 50), (50, 60), (60, lx / 2)):
        sel = (np.abs(dx) >= lo) & (np.abs(dx) < hi)
        cells = outer_cells[sel]
        print("| %g-%g | %.4f |" % (lo, hi, rho[sel][cells].mean()))
    total_out = rho.sum()
    print("outer particles %.0f; inner %.0f (mean inner density over its cells %.3f)" % (
        total_out, rho_in.sum(), rho_in[rho_in > 0.5 * n0].mean()))
    far = ~vesicle_cols
    deficit = (rho[far] - n0).sum()
    print("outside |dx| < %g: %d cells, mean density %.4f, %+.0f particles against n = %g" % (
        half, far.sum() * ly, rho[far].mean(), deficit, n0))
    # 2E on the cell grid (central differences; y one-sided at the walls)
    duy_dx = (np.roll(uy, -1, axis=0) - np.roll(uy, 1, axis=0)) / 2
    dux_dy = np.gradient(ux, axis=1)
    twoE = dux_dy + duy_dx
    slope = eta * dln
    change = (slope * (rho - n0) * twoE)[far].sum()
    uniform = (slope * (rho - n0) * gamma)[far].sum()
    print("far stress change: %.1f (with the field's 2E), %.1f (with the mean shear rate)" % (change, uniform))
    return change, uniform, gamma

if __name__ == "__main__":
    main()
