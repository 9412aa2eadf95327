#!/usr/bin/python3
"""The error of <eta_I> against core-hours, for its three estimators, from one or more mpcves runs.

For each run (an OUT.h5, or a sweep point directory holding out.h5): the samples after the run's
discard fraction (as the end-of-run summary), and for growing T (the first 16, 23, 32, ... kept
samples, up to all of them) the error of the mean of each estimator over the first T --
eta_intrinsic_strip (the strip, complete), eta_intrinsic (the wall stress) and
eta_intrinsic_stresslet (the membrane's part) -- with the error model of the C summary
(src/stats.c: from the integrated autocorrelation time).  T is converted to core-hours with the run's own timing: ranks x the loop's wall
time per step, summed over every leg of the run's log (each leg's "N particle updates in S s"
line, its timer table's rank count and the solvent particle count; a leg still running has no
such line, and its last progress line's mean rate is used instead; the 3 digits of those lines
make the rate good to 0.5 %), so a
point's cost is (core-seconds per step) x (steps in its first T kept samples); the discarded
start is not included (its cost is printed).

The log is found as --log FILE (once per input, in order), else run.log beside OUT.h5 (what
`mpcves sweep` and `mpcves ensemble` write), else OUT.log (OUT.h5's stem); --core-seconds-per-step
X overrides all of them.  A run without timing stops with one line saying what to give; of several
inputs, one that cannot be used (not written yet, too few samples, no timing) is skipped with that
line.

The figure (the path given by -o, a .png) is log-log: the error against core-hours, one colour per
run, the strip as triangles, the wall stress as squares, the stresslet as circles, each with its
1/sqrt(T) line through its last point (the longest T, whose error is the most reliable).  A table of the points and
the core-hours a --target error would need on that line is printed.

examples:
  mpirun -n 1 build/mpcves run input/vesicle_demo.ini -o ves.h5 > ves.log
  tools/accuracy.py ves.h5 -o docs/img/accuracy_eta_I_cost.png
  tools/accuracy.py /work/runs/pe82/p00*/out.h5 -o pe82_accuracy.png --target 0.08
"""

import argparse
import os
import re
import sys

sys.dont_write_bytecode = True  # no __pycache__ in the source tree
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mpcves_h5 as m  # noqa: E402
import numpy as np  # noqa: E402

ESTIMATORS = [("eta_intrinsic_strip", "strip", "^", "-"),
              ("eta_intrinsic", "wall stress", "s", "--"),
              ("eta_intrinsic_stresslet", "stresslet (membrane part)", "o", ":")]
MIN_SAMPLES = 16  # the first T: two blocking levels of 8 blocks


def log_timing(path):
    """(core-seconds per step, description, steps timed) from a run log, or None when it holds no
    timing.  A finished leg: steps = particle updates / solvent particles (the banner's count, or
    the self-check's with --quiet), core-seconds = ranks (the timer table's header) x the loop's
    seconds.  A leg still running (a banner and progress lines after the last finished leg): its
    last progress line's step and mean rate (updates/s over all ranks) with the banner's ranks."""
    if not os.path.isfile(path):  # none, or a directory or FIFO (which open would wait on)
        return None
    try:
        with open(path, errors="replace") as fh:
            text = fh.read()
    except OSError:
        return None
    particles = ranks = progress = None
    legs = []  # [updates, seconds, particles, ranks]
    for line in text.splitlines():
        b = re.match(r"mpcves \S+: .* on (\d+) ranks?,", line)
        if b:
            ranks, progress = int(b.group(1)), None
        p = (re.match(r"\s+box \d+ x \d+ cells, .*?(\d+) particles", line)
             or re.match(r"self-check: particles (\d+) ->", line))
        if p:
            particles = int(p.group(1))
        g = re.match(r"step (\d+)/\d+ .* ([0-9.eE+-]+) updates/s", line)
        if g:
            progress = (int(g.group(1)), float(g.group(2)))
        u = re.match(r"([0-9.eE+-]+) particle updates in ([0-9.eE+-]+) s", line)
        if u and particles:
            legs.append([float(u.group(1)), float(u.group(2)), particles, None])
            progress = None
        t = re.match(r"timers \((\d+) ranks?\)", line)
        if t and legs and legs[-1][3] is None:
            legs[-1][3] = int(t.group(1))
    legs = [leg for leg in legs if leg[3]]
    steps = sum(u / n for u, _, n, _ in legs)
    core_s = sum(r * sec for _, sec, _, r in legs)
    what = "%d leg%s" % (len(legs), "s" * (len(legs) != 1))
    if progress and ranks and particles and progress[1] > 0:
        run_steps = max(progress[0] - steps, 0.0)  # this leg's, if the legs ran back to back
        core_s += ranks * particles * run_steps / progress[1]
        steps += run_steps
        what = what + " and the running one's" if legs else "the running leg's"
        what += " progress lines"
    if steps <= 0:
        return None
    return core_s / steps, what, steps


def find_timing(out, log_arg, per_step):
    """(core-seconds per step, where it came from) for the run OUT.h5."""
    if per_step is not None:
        return per_step, "--core-seconds-per-step"
    here = os.path.dirname(os.path.abspath(out))
    candidates = [log_arg] if log_arg else [os.path.join(here, "run.log"),
                                            os.path.splitext(out)[0] + ".log"]
    for c in candidates:
        t = log_timing(c)
        if t:
            return t[0], "%s (%s, %.0f steps)" % (c, t[1], t[2])
    raise SystemExit("accuracy.py: %s: no timing: none of %s holds a finished leg's "
                     "'particle updates in ... s' line and timer table or a progress line; save "
                     "the run's stdout there (or give --log FILE or --core-seconds-per-step X)"
                     % (out, ", ".join(candidates)))


def prefixes(n):
    """The T (in kept samples) of the points: 16 x sqrt(2)^k below n, and n itself."""
    out, t = [], float(MIN_SAMPLES)
    while int(t) < n:
        out.append(int(t))
        t *= np.sqrt(2.0)
    return out + [n] if n >= MIN_SAMPLES else []


def analyse(path, log_arg, per_step, discard):
    if os.path.isdir(path):
        path = os.path.join(path, "out.h5")
    with m.Run(path, discard) as run:
        if not run.has_vesicle:
            raise SystemExit("accuracy.py: %s has no vesicle (no observables/eta_intrinsic)" % path)
        cs, source = find_timing(path, log_arg, per_step)
        tau_c = run.tau_c
        dt = run.dt
        res = {"path": path, "source": source, "core_s_per_step": cs, "tau_c": tau_c,
               "lambda": run.pnum("vesicle", "viscosity_contrast"),
               "ranks": int(run.pnum("derived", "ranks", 1)), "est": {}}
        for name, label, _, _ in ESTIMATORS:
            s = run.series(name)
            v, step = s.value[s.kept], s.step[s.kept]
            ok = np.isfinite(v)
            v, step = v[ok], step[ok]
            if len(v) < MIN_SAMPLES:
                raise SystemExit("accuracy.py: %s: %d kept samples of %s, fewer than %d"
                                 % (path, len(v), name, MIN_SAMPLES))
            first = int(s.step[~s.kept][-1]) if (~s.kept).any() else 0  # last discarded step
            rows = []
            for t in prefixes(len(v)):
                steps = float(step[t - 1] - first)
                mean, err, _ = m.mean_err(v[:t])
                rows.append((t, steps * dt / tau_c, steps * cs / 3600.0, mean, err))
            res["est"][name] = np.array(rows)
            res["discard_core_h"] = first * cs / 3600.0
    return res


def main():
    p = m.ArgumentParser(description=__doc__.split("\n\n")[0],
                         epilog=__doc__.split("\n\n", 1)[1],
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("files", nargs="+", metavar="OUT.h5|POINT_DIR", help="mpcves outputs")
    p.add_argument("-o", "--output", required=True, metavar="FIG.png", help="the figure to write")
    p.add_argument("--log", action="append", default=[], metavar="FILE",
                   help="the run's stdout (one per input, in order)")
    p.add_argument("--core-seconds-per-step", type=m.positive, default=None, metavar="X",
                   help="the cost of a step (a number > 0), for every input (instead of the logs)")
    p.add_argument("--discard", type=m.fraction, default=None, metavar="F",
                   help="leading fraction left out, in [0, 1) (default: the run's run.discard)")
    p.add_argument("--target", type=m.positive, action="append", default=[], metavar="E",
                   help="print the core-hours each estimator needs for the error E (repeatable)")
    p.add_argument("--title", default=None, help="the figure's title")
    a = p.parse_intermixed_args()  # FILE --log LOG FILE --log LOG ...
    plt = m.setup_matplotlib()
    probe = plt.figure()
    kinds = probe.canvas.get_supported_filetypes()
    plt.close(probe)
    ext = os.path.splitext(a.output)[1][1:].lower()
    if ext not in kinds:
        p.error("argument -o/--output: %s: %s; give FIG.png (or another of %s)"
                % (a.output, "no file type" if not ext else "matplotlib writes no .%s" % ext,
                   ", ".join("." + k for k in sorted(kinds))))
    m.make_dir(os.path.dirname(os.path.abspath(a.output)), "-o")
    if a.log and len(a.log) != len(a.files):
        raise SystemExit("accuracy.py: %d --log for %d inputs; give one per input, in order"
                         % (len(a.log), len(a.files)))
    for log in a.log:
        m.check_file(log, "the run's stdout (a text file) as --log")
    runs = []
    for i, f in enumerate(a.files):
        try:
            runs.append(analyse(f, a.log[i] if a.log else None, a.core_seconds_per_step, a.discard))
        except (SystemExit, KeyError) as e:  # an unusable point of a sweep (not started, too short)
            if len(a.files) == 1:
                raise
            print("skipped: %s" % (e.args[0] if e.args else e), file=sys.stderr)
    if not runs:
        raise SystemExit("accuracy.py: none of the %d inputs could be used" % len(a.files))

    for r in runs:
        print("%s: lambda = %g, %d rank(s), %.4g core-s per step from %s; the discarded start "
              "cost %.3g core-hours" % (r["path"], r["lambda"], r["ranks"], r["core_s_per_step"],
                                        r["source"], r["discard_core_h"]))
        print("  %-12s %6s %9s %11s   %-24s" % ("estimator", "T", "T/tau_c", "core-h",
                                              "<eta_I> +- error"))
        for name, label, _, _ in ESTIMATORS:
            for t, ttc, ch, mean, err in r["est"][name]:
                print("  %-12s %6d %9.3f %11.4g   %s" % (label, t, ttc, ch, m.fmt(mean, err)))
            t, ttc, ch, mean, err = r["est"][name][-1]
            for e in a.target:
                print("  %s: +- %g needs about %.3g core-hours (%.3g tau_c) at 1/sqrt(T) from the "
                      "last point" % (label, e, ch * (err / e) ** 2, ttc * (err / e) ** 2))

    fig, ax = plt.subplots(figsize=(6.4, 4.6))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, r in enumerate(runs):
        c = colours[i % len(colours)]
        tag = os.path.basename(os.path.dirname(os.path.abspath(r["path"]))) \
            if os.path.basename(r["path"]) == "out.h5" else os.path.basename(r["path"])
        for name, label, marker, ls in ESTIMATORS:
            d = r["est"][name]
            good = d[:, 4] > 0
            ax.plot(d[good, 2], d[good, 4], marker=marker, ls="none", color=c, ms=4,
                    mfc=c if marker == "o" else "none",
                    label="%s, %s (λ=%g)" % (tag, label, r["lambda"]))
            ch, err = d[-1, 2], d[-1, 4]
            x = np.array([d[0, 2], d[-1, 2]])
            ax.plot(x, err * np.sqrt(ch / x), ls=ls, color=c, lw=0.8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("core-hours of the averaged time T (this machine's timing)")
    ax.set_ylabel(r"error of $\langle\eta_I\rangle$ over the first T")
    ax.set_title(a.title or r"error of $\langle\eta_I\rangle$ against cost; lines: $1/\sqrt{T}$")
    ax.legend(fontsize=7, ncol=1 if len(runs) < 4 else 2)
    fig.tight_layout()
    fig.savefig(a.output)
    print("wrote %s" % a.output)


if __name__ == "__main__":
    m.guarded(main)
