#!/usr/bin/python3
"""The strip's eta_I against the wall stress's, point by point, from the campaign's CSV.
At kappa/(kT R0) = 65.8 and 164.5 both are first recomputed at one eta_out per kappa (72.76, the
reference of 2026-12-24, and 181.68, the mean of the three of 2026-12-25; the CSV's rows used 73.13
or 72.76, and 178.87 or 182.04); 6.58 keeps each row's own:
  wall:  eta_I = (eta - eta_out) / (eta_out phi), phi = S* pi R0^2 / (L_x L_y);
  strip: eta_I moves by -(eta_I + A_strip/S0) / eta_out per unit of eta_out, A_strip the default
         strip's area, about 23 columns x L_y at R0 = 7.6 (the strip's viscous part of one run:
         22.8 columns); the correction is below 0.14 here.
The gap's error is sqrt(err_wall^2 - err_strip^2), at least err_wall / 2: the strip's noise is the
part of the wall stress's that comes from the strip's area, and the two share the trajectory. Where
the errors are those of short runs (kappa = 6.58, 8.7 tau_c) the weighted mean is not to be trusted:
its chi^2 says so, and the plain mean's scatter is the error to read.
usage: strip_vs_wall.py CSV [--plot PNG]   (PNG: both estimators against lambda at kappa = 65.8
and 164.5, one panel per S*)"""
import csv, math, sys

R0, LX, LY, STRIP_COLUMNS = 7.6, 144, 44, 23.0
# one eta_out per kappa (see above); a kappa not named keeps each row's own
ETA_OUT = {65.8: 72.76, 164.5: 181.68}

def main():
    args = sys.argv[1:]
    png = None
    if "--plot" in args:
        k = args.index("--plot")
        if k + 1 >= len(args):
            raise SystemExit(__doc__)
        png = args[k + 1]
        del args[k:k + 2]
    if len(args) != 1:
        raise SystemExit(__doc__)
    rows = [r for r in csv.DictReader(open(args[0], newline="")) if r["status"] == "finished"]
    points = []
    by_kappa = {}
    print("| point | kappa | S* | lambda | eta_out | strip | wall | wall - strip |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        kappa, S = float(r["bending"]), float(r["reduced_area"])
        phi = S * math.pi * R0 ** 2 / (LX * LY)
        eta, eta_err, eta_out = float(r["eta"]), float(r["eta_err"]), float(r["eta_out"])
        strip, strip_err = float(r["eta_I_strip"]), float(r["eta_I_strip_err"])
        new = ETA_OUT.get(kappa, eta_out)
        a_strip = STRIP_COLUMNS * LY / (phi * LX * LY)
        wall = (eta - new) / (new * phi)
        wall_err = eta_err / (new * phi)
        strip -= (strip + a_strip) / eta_out * (new - eta_out)
        gap, gap_err = wall - strip, math.sqrt(max(wall_err ** 2 - strip_err ** 2, 0.25 * wall_err ** 2))
        # the gap's change per unit of eta_out: the wall's -1/(eta_out phi), the strip's as above
        slope = (-1 / phi + strip + a_strip) / new
        by_kappa.setdefault(kappa, []).append((gap, gap_err, slope))
        points.append((kappa, S, float(r["viscosity_contrast"]), strip, strip_err, wall, wall_err))
        if kappa > 100:
            print("| %s | %g | %g | %g | %.2f | %.3f ± %.3f | %.3f ± %.3f | %+.3f ± %.3f |" % (
                r["directory"], kappa, S, float(r["viscosity_contrast"]), new, strip, strip_err,
                wall, wall_err, gap, gap_err))
    print()
    for kappa in sorted(by_kappa):
        g = by_kappa[kappa]
        w = [1 / e ** 2 for _, e, _ in g]
        mean = sum(x * wi for (x, _, _), wi in zip(g, w)) / sum(w)
        chi2 = sum((x - mean) ** 2 * wi for (x, _, _), wi in zip(g, w))
        plain = sum(x for x, _, _ in g) / len(g)
        sd = math.sqrt(sum((x - plain) ** 2 for x, _, _ in g) / (len(g) - 1))
        slope = sum(s for _, _, s in g) / len(g)
        print("kappa %6g: %2d points, wall - strip = %+.3f ± %.3f (weighted; chi2 %.1f for %d dof), "
              "%+.3f ± %.3f (plain mean, scatter/sqrt(N)); per unit of eta_out %+.3f" % (
                  kappa, len(g), mean, 1 / math.sqrt(sum(w)), chi2, len(g) - 1, plain,
                  sd / math.sqrt(len(g)), slope))
    if png:
        plot(points, png)


def plot(points, png):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    areas = sorted({p[1] for p in points})
    fig, axes = plt.subplots(1, len(areas), figsize=(5.2 * len(areas), 4.2), squeeze=False)
    for ax, S in zip(axes[0], areas):
        for kappa, color in ((65.8, "C1"), (164.5, "C2")):
            ps = sorted((p for p in points if p[0] == kappa and p[1] == S), key=lambda p: p[2])
            if not ps:
                continue
            lam = [p[2] for p in ps]
            ax.errorbar(lam, [p[3] for p in ps], [p[4] for p in ps], fmt="o-", ms=4, capsize=3,
                        color=color, label=r"$\kappa^*$ = %g, strip" % kappa)
            ax.errorbar(lam, [p[5] for p in ps], [p[6] for p in ps], fmt="s--", ms=4, capsize=3,
                        color=color, mfc="none", label=r"$\kappa^*$ = %g, wall stress" % kappa)
        ax.set_xscale("log")
        ax.set_xlabel(r"$\lambda$")
        ax.set_ylabel(r"$\langle\eta_I\rangle$")
        ax.set_title(r"$S^*$ = %g: the strip reads high where the flow" "\n"
                     r"compresses the solvent ($\Pi$ = 0.11, 0.28)" % S, fontsize=10)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(png, dpi=110)
    print("wrote %s" % png)


if __name__ == "__main__":
    main()
