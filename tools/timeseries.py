#!/usr/bin/python3
"""Time series of an mpcves run, with running means, and their means with block errors.

With a vesicle: a 4-panel figure of the intrinsic viscosity eta_I, the inclination Theta, the
asphericity A and the centre height y_cm/L_y against t/tau_c (as the paper's figures 1, 3, 5, 9).
Without one: the wall-stress viscosity (with the formula value) and the temperature (with kT)
against the simulation time.  The running mean starts after the discarded leading fraction (shaded).

Writes timeseries.png; prints mean +- error (from the integrated autocorrelation time, Sokal's
window, as the C summary) of each quantity over the samples after the discard fraction.

example:  tools/timeseries.py run.h5 -o plots/
"""

import os
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402


def panels(run):
    """Rows (name for stdout, y-axis label, math symbol, Series, scale, reference, its name)."""
    out = []
    if run.has_vesicle:
        out.append(("eta_I", r"$\eta_I$", r"\eta_I", run.series("eta_intrinsic"), 1.0, None, None))
        out.append(("Theta [rad]", r"$\Theta$  [rad]", r"\Theta", run.series("inclination"), 1.0,
                    None, None))
        out.append(("A", r"asphericity $A$", "A", run.series("asphericity"), 1.0, None, None))
        out.append(("y_cm/L_y", r"$y_{cm}/L_y$", "y_{cm}/L_y", run.series("center_of_mass", 1),
                    1.0 / run.cells_y, 0.5, "centre"))
        return out
    eta_f = run.pnum("derived", "eta_formula")
    if run.has("viscosity"):
        out.append(("eta", r"$\eta$  [$m/t$]", r"\eta", run.series("viscosity"), 1.0, eta_f,
                    "formula"))
    if run.has("poiseuille_viscosity"):
        out.append(("eta_Poiseuille", r"$\eta_{\rm P}$  [$m/t$]", r"\eta_{\rm P}",
                    run.series("poiseuille_viscosity"), 1.0, eta_f, "formula"))
    out.append(("T", r"temperature  [energy]", "T", run.series("temperature"), 1.0, run.kT,
                "$k_BT$"))
    return out


def extra(run):
    """Quantities printed but not plotted: (name, Series, scale, offset)."""
    out = []
    if run.has_vesicle:
        if run.has("viscosity"):
            out.append(("eta", run.series("viscosity"), 1.0, 0.0))
        out.append(("T", run.series("temperature"), 1.0, 0.0))
        out.append(("y_cm [a]", run.series("center_of_mass", 1), 1.0, 0.0))
        out.append(("membrane T", run.series("membrane_temperature"), 1.0, 0.0))
        out.append(("S/S0 - 1", run.series("area"), 1.0 / run.pnum("derived", "s0"), -1.0))
        out.append(("L/L0 - 1", run.series("contour_length"), 1.0 / run.pnum("derived", "l0"),
                    -1.0))
    elif run.has("wall_stress"):
        out.append(("sigma_bottom", run.series("wall_stress", 0), 1.0, 0.0))
        out.append(("sigma_top", run.series("wall_stress", 1), 1.0, 0.0))
    return out


def analyse(run, png):
    plt = m.setup_matplotlib()
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    run.header()
    rows = panels(run)
    n = len(rows)
    height = 1.2 + 1.9 * n
    fig, axes = plt.subplots(n, 1, figsize=(7.5, height), sharex=True, squeeze=False)
    axes = axes[:, 0]
    # the discarded start: up to where the kept samples begin (for a run not yet past its discard
    # point, inside the samples present, not at discard x run.steps)
    t_discard, _ = run.time_axis(run.kept_start(rows[0][3]) if rows[0][3].kept.any() else 0.0)
    print("%-16s %28s %8s" % ("quantity", "mean +- error", "samples"))
    tlabel = ""
    for ax, (name, ylabel, sym, s, scale, ref, refname) in zip(axes, rows):
        t, tlabel = run.time_axis(s.time)
        v = s.value * scale
        kv = v[s.kept]
        mean, err, ns = run.mean_err(s.name, s.column)  # as the summary: error model and window
        mean, err = mean * scale, err * abs(scale)
        print("%-16s %28s %8d" % (name, m.fmt(mean, err), ns))
        ax.plot(t, v, "-", color="0.55", lw=0.7)
        ok = np.isfinite(kv)
        if ok.any():
            ax.plot(t[s.kept][ok], m.running_mean(kv[ok]), "-", color="C3", lw=1.8)
        title = r"$\langle %s \rangle = %s$" % (sym, m.fmt(mean, err).replace("+-", r"\pm"))
        if ref is not None and np.isfinite(ref):
            ax.axhline(ref, color="C0", ls="--", lw=1.1)
            if refname in ("formula", "$k_BT$"):
                title += "   (%s = %.4g)" % (refname, ref)
        ax.set_title(title, loc="right", fontsize=9, pad=3)
        if len(t) and np.isfinite(t_discard) and t_discard > 0:
            ax.axvspan(0, t_discard, color="0.85", alpha=0.6, lw=0)
        ax.set_ylabel(ylabel)
        ax.margins(x=0.01)
    axes[-1].set_xlabel(tlabel)
    axes[-1].set_xlim(left=0)
    handles = [Line2D([], [], color="0.55", lw=0.7, label="samples"),
               Line2D([], [], color="C3", lw=1.8, label="running mean (after discard)"),
               Patch(color="0.85", label="discarded (first %g%%)" % (100 * run.discard))]
    if any(r[5] is not None for r in rows):
        handles.append(Line2D([], [], color="C0", ls="--", lw=1.1,
                              label="channel centre" if run.has_vesicle else "formula / $k_BT$"))
    fig.suptitle(run.short_title(), fontsize=10, y=1 - 0.08 / height, va="top")
    fig.legend(handles=handles, loc="upper center", ncol=len(handles), frameon=False,
               bbox_to_anchor=(0.5, 1 - 0.38 / height))
    fig.tight_layout()
    fig.subplots_adjust(top=1 - 0.95 / height)
    fig.savefig(png)
    plt.close(fig)
    for name, s, scale, offset in extra(run):
        mean, err, ns = m.mean_err(s.kept_value() * scale + offset)
        print("%-16s %28s %8d" % (name, m.fmt(mean, err), ns))
    if run.has_vesicle:
        s = run.series("inclination")
        if s.kept.any():
            print("kept span: %.4g tau_c" % (run.kept_span(s) / run.tau_c))
    print("wrote %s" % png)


def main():
    p = m.parser(__doc__)
    args = p.parse_args()
    m.each_file(args, lambda run, out: analyse(run, out("timeseries.png")))


if __name__ == "__main__":
    m.guarded(main)
