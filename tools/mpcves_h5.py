#!/usr/bin/python3
"""mpcves_h5 — shared reading and statistics code for the mpcves analysis tools.

Reads one mpcves output file (H5MD 1.1): the parameters/<section> attributes and the
observables/<name> time series (each a group with step, time, value).  The statistics follow the C
code (src/stats.c, src/sim.c):

* a sample is kept for statistics when its step > discard * steps (parameters/run), as in the
  end-of-run summary;
* the error bar of a mean comes from the series' integrated autocorrelation time with Sokal's
  automatic window, as src/stats.c computes it for the summary (mean_error); too short a series
  for one is flagged, as the summary's "too short a run for an error bar". The Flyvbjerg-Petersen
  blocking table (blocking_table) is kept for tools/blocking.py, which shows the plateau.

The scripts in this directory import it after putting their own directory on sys.path.
"""

import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read files that are still being written

import argparse  # noqa: E402
import math  # noqa: E402
import signal  # noqa: E402
import stat  # noqa: E402

import numpy as np  # noqa: E402

try:
    import h5py  # noqa: E402
except ImportError:  # pragma: no cover
    sys.exit("mpcves tools: h5py is missing; run the tools with Debian's /usr/bin/python3 "
             "(apt-get install python3-h5py python3-numpy python3-matplotlib)")

MIN_BLOCKS = 8  # blocking levels shown by tools/blocking.py need this many blocks
WINDOW_C = 6.0  # as STATS_WINDOW_C in src/stats.h
MIN_INDEPENDENT = 10.0  # as STATS_MIN_INDEPENDENT

if hasattr(signal, "SIGPIPE"):  # quiet exit when the output goes to e.g. head
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)


# ----------------------------------------------------------------------------------------------
# Blocking (Flyvbjerg & Petersen): the plateau table of tools/blocking.py

def block_levels(n):
    """Number of blocking levels k (blocks of 2^k samples) with at least MIN_BLOCKS blocks."""
    k = 0
    while (n >> k) >= MIN_BLOCKS:
        k += 1
    return k


def block_error_level(v, k):
    """Standard error of the mean from the means of blocks of 2^k samples (0 if < 2 blocks)."""
    v = np.asarray(v, dtype=float)
    b = 1 << k
    nb = len(v) // b
    if nb < 2:
        return 0.0
    m = v[:nb * b].reshape(nb, b).mean(axis=1)
    mean = m.mean()
    var = (m * m).mean() - mean * mean
    return float(np.sqrt(var / (nb - 1))) if var > 0 else 0.0


def mean_error(v, min_window=0):
    """(error of the mean, tau_int in samples, independent samples, too_short), as
    stats_mean_error_window() in src/stats.c: Sokal's automatic window (the smallest W >= WINDOW_C
    tau(W), and W >= min_window), corrected by (1 + (2W + 1)/n) for subtracting the sample mean;
    too short when fewer than MIN_INDEPENDENT independent samples or no window within half the
    series."""
    v = np.asarray(v, dtype=float)
    n = len(v)
    if n < 2:
        return float("nan"), float("nan"), float("nan"), True
    x = v - v.mean()
    var = float(x @ x) / n
    if not var > 0:
        return 0.0, 0.5, float(n), n < 2 * MIN_INDEPENDENT
    tau, w = 0.5, 0
    for t in range(1, n // 2):
        tau += float(x[:-t] @ x[t:]) / (n * var)
        if t >= WINDOW_C * tau and t >= min_window:
            w = t
            break
    found = w > 0
    if not found:
        w = n // 2
    tau = max(tau * (1 + (2 * w + 1) / n), 0.5 / n)
    independent = n / (2 * tau)
    return (float(np.sqrt(var * 2 * tau / (n - 1))), tau, independent,
            (not found) or independent < MIN_INDEPENDENT or n < 2 * MIN_INDEPENDENT)


def blocking_table(v):
    """Rows (k, block size, blocks, standard error, its uncertainty, used for the plateau) for
    every level that still has at least two blocks."""
    v = np.asarray(v, dtype=float)
    n, levels, rows, k = len(v), block_levels(len(v)), [], 0
    while (n >> k) >= 2:
        nb = n >> k
        e = block_error_level(v, k)
        rows.append((k, 1 << k, nb, e, e / np.sqrt(2.0 * (nb - 1)), k < levels))
        k += 1
    return rows


def mean_err(v):
    """(mean, error of the mean as the summary quotes it, number of samples) of the finite values
    of v."""
    v = np.asarray(v, dtype=float)
    v = v[np.isfinite(v)]
    if len(v) == 0:
        return float("nan"), float("nan"), 0
    return float(v.mean()), mean_error(v)[0], len(v)


def running_mean(v):
    v = np.asarray(v, dtype=float)
    return np.cumsum(v) / np.arange(1, len(v) + 1) if len(v) else v


def fmt(mean, err, digits=2):
    """'mean +- err' with the mean given to the error's precision (plus one digit); a mean without
    a finite error bar (too short a run) says so instead of printing '+- nan'."""
    if not np.isfinite(mean):
        return "nan"
    if not np.isfinite(err):
        return "%.6g (no error bar)" % mean
    if err <= 0:
        return "%.6g +- 0" % mean
    lead = int(np.floor(np.log10(err)))
    dec = max(0, digits - 1 - lead)
    if dec > 12:
        return "%.6g +- %.2g" % (mean, err)
    return "%.*f +- %.*f" % (dec, mean, dec, err)


# ----------------------------------------------------------------------------------------------
# Reading

def _decode(x):
    if isinstance(x, (bytes, np.bytes_)):
        return x.decode("utf-8", "replace")
    if isinstance(x, np.ndarray) and x.shape == ():
        return _decode(x[()])
    if isinstance(x, np.generic):
        return x.item()
    return x


def monotonic_rows(step):
    """Indices of the rows that form the latest strictly increasing history of step: a row is
    dropped when a later row has the same or a smaller step (output appended after a restart
    from an earlier checkpoint)."""
    step = np.asarray(step)
    if len(step) < 2 or np.all(np.diff(step) > 0):
        return np.arange(len(step))
    later_min = np.minimum.accumulate(step[::-1])[::-1]  # min over rows i..end
    keep = np.ones(len(step), dtype=bool)
    keep[:-1] = step[:-1] < later_min[1:]
    return np.flatnonzero(keep)


class Series:
    """One observables/<name> group: step [T], time [T], value [T] or [T][k]."""

    def __init__(self, name, step, time, value, unit, kept, rows=None, column=None):
        self.name, self.step, self.time, self.value, self.unit = name, step, time, value, unit
        self.column = column  # the value's column of observables/<name>, or None
        self.kept = kept  # boolean mask: sample used for statistics
        # for a lazily read value (an h5py dataset): its row of each sample
        self.rows = np.arange(len(step)) if rows is None else rows

    def __len__(self):
        return len(self.step)

    def kept_value(self):
        return self.value[self.kept]


def one_line(e):
    """An OSError (h5py's, or the system's) as one short line: the system's words for its errno,
    else its text with the line breaks of HDF5's dumps removed."""
    errno = getattr(e, "errno", None)
    if isinstance(errno, int) and errno > 0:
        return os.strerror(errno)
    return " ".join(str(e).split()) or type(e).__name__


def check_file(path, what="an mpcves output file (.h5)"):
    """Stop with one line unless path is an existing regular file (a directory or a FIFO is
    refused before anything opens it: opening a FIFO would wait for a writer)."""
    try:
        st = os.stat(path)
    except OSError as e:
        raise SystemExit("%s: %s; give %s" % (path, one_line(e), what))
    if stat.S_ISDIR(st.st_mode):
        raise SystemExit("%s: a directory, not a file; give %s" % (path, what))
    if not stat.S_ISREG(st.st_mode):
        if stat.S_ISFIFO(st.st_mode):
            kind = "a FIFO"
        elif stat.S_ISSOCK(st.st_mode):
            kind = "a socket"
        elif stat.S_ISCHR(st.st_mode) or stat.S_ISBLK(st.st_mode):
            kind = "a device"
        else:
            kind = "something"
        raise SystemExit("%s: %s, not a regular file; give %s" % (path, kind, what))


def open_h5(path, what="an mpcves output file (.h5)"):
    """h5py.File(path, "r"), or one line naming path when it is not a readable HDF5 file."""
    check_file(path, what)
    try:
        return h5py.File(path, "r")
    except OSError as e:
        raise SystemExit("%s: cannot open as HDF5 (%s); give %s" % (path, one_line(e), what))


def open_text(path, what):
    """open(path) of a text file (a CSV, a table, a log), or one line naming it."""
    check_file(path, what)
    try:
        return open(path, newline="", errors="replace")
    except OSError as e:
        raise SystemExit("%s: cannot read (%s); give %s" % (path, one_line(e), what))


class Run:
    """An open mpcves output file."""

    def __init__(self, path, discard=None):
        self.path = path
        self.f = open_h5(path)
        if "observables" not in self.f and "rng" in self.f and "root" in self.f:
            raise SystemExit("%s: a checkpoint (for mpcves run --restart), not an output file"
                             % path)
        if "observables" not in self.f or "parameters" not in self.f:
            raise SystemExit("%s: not an mpcves output file (no observables/ or parameters/)"
                             % path)
        if discard is None:
            discard = self.pnum("run", "discard", 0.1)
            if not 0 <= discard < 1:
                self.f.close()
                raise SystemExit("%s: parameters/run discard = %s is not a fraction in [0, 1); "
                                 "give --discard F" % (path, self.param("run", "discard")))
        self.discard = discard
        self.steps = self.param("run", "steps", None)
        self.fallback = False  # kept_mask left out a leading fraction of the rows present instead
        self._fallback_warned = False
        self._rewind_warned = False

    def close(self):
        self.f.close()

    def __enter__(self):
        return self

    def __exit__(self, *a):
        self.close()

    # parameters --------------------------------------------------------------------------------
    def param(self, section, key, default=None):
        g = self.f.get("parameters/" + section)
        if g is None or key not in g.attrs:
            return default
        return _decode(g.attrs[key])

    def pnum(self, section, key, default=float("nan")):
        """A numeric parameter (NaN, or default, if absent or text such as 'auto')."""
        v = self.param(section, key, None)
        try:
            return float(v)
        except (TypeError, ValueError):
            return default

    def text(self, name):
        """parameters/scene or parameters/overrides as text."""
        d = self.f.get("parameters/" + name)
        return "" if d is None else str(_decode(d[()]))

    @property
    def has_vesicle(self):
        # parameters/vesicle is written for every run (defaults); the observables tell.
        return "observables/eta_intrinsic" in self.f

    @property
    def cells_x(self):
        return int(self.pnum("box", "cells_x"))

    @property
    def cells_y(self):
        return int(self.pnum("box", "cells_y"))

    @property
    def dt(self):
        d = self.pnum("derived", "dt")
        return d if np.isfinite(d) else self.pnum("solvent", "dt")

    @property
    def kT(self):
        return self.pnum("solvent", "kT", 1.0)

    @property
    def tau_c(self):
        return self.pnum("derived", "tau_c") if self.has_vesicle else float("nan")

    @property
    def wall_velocity(self):
        v = self.pnum("derived", "wall_velocity")
        return v if np.isfinite(v) else self.pnum("walls", "velocity", 0.0)

    @property
    def walls(self):
        return str(self.param("walls", "enabled", "true")).lower() != "false"

    # time series -------------------------------------------------------------------------------
    def has(self, name):
        return "observables/" + name in self.f

    def series(self, name, column=None):
        """The observables/<name> series, trimmed to the rows present in step, time and value
        (a file still being written may have them of different lengths)."""
        key = "observables/" + name
        if key not in self.f:
            raise KeyError("%s: no %s (observables: %s)" % (self.path, key,
                           ", ".join(sorted(self.f["observables"].keys()))))
        return self._series(self.f[key], name, column)

    def _series(self, g, name, column=None, lazy=False):
        n = min(len(g["step"]), len(g["time"]), len(g["value"]))
        step = g["step"][:n]
        time = g["time"][:n]
        unit = _decode(g["value"].attrs.get("unit", ""))
        rows = monotonic_rows(step)
        if len(rows) < n and not self._rewind_warned:
            print("warning: %s: %s has steps that do not increase (output appended after a "
                  "restart from an earlier checkpoint?); using the latest history, %d of %d rows "
                  "(likewise in every series)" % (self.path, g.name, len(rows), n),
                  file=sys.stderr)
            self._rewind_warned = True
        step, time = step[rows], time[rows]
        if lazy:  # the h5py dataset itself (rows beyond n may exist in a file being written)
            return Series(name, step, time, g["value"], unit, self.kept_mask(step), rows)
        value = g["value"][:n] if column is None else g["value"][:n, column]
        return Series(name, step, time, np.asarray(value, dtype=float)[rows], unit,
                      self.kept_mask(step), column=column)

    # the wall-stress means' errors (src/observables.c, obs_init)
    BALANCED = ("viscosity", "eta_intrinsic")
    # with a vesicle, the errors of the eta_I estimators and of the stresses they come from take a
    # window of at least 1 tau_c (SLOW_WINDOW in src/observables.c)
    SLOW_WINDOW = ("viscosity", "wall_stress", "eta_intrinsic", "stresslet",
                   "eta_intrinsic_stresslet", "strip_stress", "eta_intrinsic_strip")

    def min_window(self, name):
        """The smallest autocorrelation window (samples) of the error of name's mean."""
        if name not in self.SLOW_WINDOW or not self.has_vesicle or not self.has(name):
            return 0
        s = self.series(name)
        every = s.time[1] - s.time[0] if len(s) >= 2 else float("nan")
        if not (np.isfinite(self.tau_c) and every > 0):
            return 0
        return int(np.floor(self.tau_c / every + 0.5))  # as lround in C

    def error_values(self, name, column=None):
        """The kept values whose autocorrelation gives the error of the kept mean of name: for the
        wall-stress means (viscosity, eta_intrinsic), each window's value less the change of the
        momentum moment M over it, dM / (L_x L_y T_w gamma_dot) (over eta_out phi for eta_I), a
        total derivative the next windows pay back; the raw values for everything else, or where
        M is missing or not finite."""
        s = self.series(name, column)
        v = s.kept_value()
        if name not in self.BALANCED or not self.has("momentum_moment") or len(s) < 2:
            return v
        M = self.series("momentum_moment")
        gd = self.pnum("derived", "gamma_dot")
        if len(M) != len(s) or not np.all(M.step == s.step) or not (gd != 0):
            return v
        idx = np.flatnonzero(s.kept)
        idx = idx[idx >= 1]
        dM = M.value[idx] - M.value[idx - 1]
        if not np.all(np.isfinite(dM)):
            return v
        scale = 1.0 / (self.cells_x * self.cells_y * (s.time[1] - s.time[0]) * gd)
        if name == "eta_intrinsic":
            scale /= self.pnum("derived", "eta_out") * self.pnum("derived", "phi")
        return s.value[idx] - scale * dM

    def mean_err(self, name, column=None):
        """(mean, error, samples) of the kept part of name, as the summary gives them: the mean
        of the kept values, the error from error_values."""
        v = self.series(name, column).kept_value()
        mean, _, n = mean_err(v)
        e = self.error_values(name, column)
        w = self.min_window(name)
        return mean, mean_error(e[np.isfinite(e)], w)[0] if n else float("nan"), n

    def positions(self):
        """particles/membrane/position as a Series whose value is the h5py dataset
        [T][N_p][2] (x unwrapped), read on demand: it can be large."""
        g = self.f.get("particles/membrane/position")
        if g is None:
            raise KeyError("%s: no particles/membrane/position" % self.path)
        return self._series(g, "position", lazy=True)

    def kept_mask(self, step):
        """Samples used for statistics: step > discard * steps (src/sim.c).  If that keeps nothing
        (a file read early in its run), the leading discard fraction of the present rows is left
        out instead, with a warning."""
        step = np.asarray(step)
        if self.steps is not None and np.isfinite(float(self.steps)):
            kept = step > self.discard * float(self.steps)
            if kept.any() or len(step) == 0:
                return kept
        self.fallback = True
        if not self._fallback_warned:
            print("warning: %s: no sample past the discard point yet; leaving out the first %g of "
                  "the %d samples present" % (self.path, self.discard, len(step)), file=sys.stderr)
            self._fallback_warned = True
        return np.arange(len(step)) >= int(np.ceil(self.discard * len(step)))

    def discard_step(self):
        """The nominal discard point, discard x run.steps (a run not yet past it keeps samples
        before it: see kept_start)."""
        return self.discard * float(self.steps) if self.steps is not None else 0.0

    def kept_start(self, s):
        """The time at which the kept samples of the Series s begin: the time of the last sample
        left out (each sample covers the sample_every steps before its time), which is discard x
        run.steps x dt for a run past its discard point; for a run not yet past it (kept_mask's
        fallback) a time inside the samples present, never after the last.  NaN if none is
        kept."""
        idx = np.flatnonzero(s.kept)
        if len(idx) == 0:
            return float("nan")
        i = idx[0]
        if i > 0:
            return float(s.time[i - 1])
        if len(s) >= 2:
            return max(0.0, float(s.time[0] - (s.time[1] - s.time[0])))
        return 0.0

    def kept_span(self, s):
        """The time the kept samples of s cover (NaN if none is kept)."""
        return float(s.time[-1]) - self.kept_start(s) if s.kept.any() else float("nan")

    def incomplete(self):
        """One line when the samples stop short of run.steps (the run is still being written, or
        it stopped or was killed before its end), else None."""
        if "observables/temperature" not in self.f or self.steps is None:
            return None
        steps, every = float(self.steps), self.pnum("run", "sample_every")
        g = self.f["observables/temperature/step"]
        last = int(g[len(g) - 1]) if len(g) else 0
        if not (np.isfinite(steps) and np.isfinite(every) and every > 0) or last + every > steps:
            return None
        target = str(self.param("run", "target_error", "none"))
        ckpt = str(self.param("run", "checkpoint", "none"))
        why = ("still running, or stopped before its end: "
               + ("continue it with mpcves run SCENE --restart %s" % ckpt
                  if ckpt.lower() != "none" else "it writes no checkpoint (run.checkpoint = none)"))
        if target.lower() != "none":
            why = "stopped at its run.target_error = %s, or %s" % (target, why)
        return ("note: %s: an incomplete run: its last sample is at step %d of run.steps = %d (%s)"
                % (self.path, last, steps, why))

    # time axis ---------------------------------------------------------------------------------
    def time_axis(self, time):
        """(t, label): in units of tau_c with a vesicle, else in simulation time."""
        tc = self.tau_c
        if self.has_vesicle and np.isfinite(tc) and tc > 0:
            return np.asarray(time) / tc, r"$t/\tau_c$"
        return np.asarray(time), r"$t$  [$a\sqrt{m/k_BT}$]"

    def header(self, out=sys.stdout):
        """A few lines describing the run."""
        print("file: %s" % self.path, file=out)
        desc = "box %d x %d, dt = %g, n = %g, kT = %g" % (
            self.cells_x, self.cells_y, self.dt, self.pnum("solvent", "density"), self.kT)
        if self.has_vesicle:
            desc += (", vesicle R0 = %g, S* = %g, lambda = %g, kappa/(kT R0) = %g, tau_c = %.5g"
                     % (self.pnum("vesicle", "radius"), self.pnum("vesicle", "reduced_area"),
                        self.pnum("vesicle", "viscosity_contrast"), self.pnum("vesicle", "bending"),
                        self.tau_c))
        else:
            desc += ", v_wall = %g" % self.wall_velocity if self.walls else ", no walls"
        print("run: " + desc, file=out)
        ov = " ".join(s for s in self.text("overrides").split("\n") if s and
                      not s.startswith("run.output="))
        if ov:
            print("overrides: " + ov, file=out)
        if "observables/temperature" in self.f:
            s = self.series("temperature")
            if self.fallback and s.kept.any():
                print("samples: %d, %d kept (from step %d: none is past the discard point, step "
                      "%g = discard %g x %d steps, so the first %g of the samples present are "
                      "left out)" % (len(s), int(s.kept.sum()), s.step[s.kept][0],
                                     self.discard_step(), self.discard, float(self.steps),
                                     self.discard), file=out)
            else:
                print("samples: %d, %d kept (step > %g = discard %g x %s steps)"
                      % (len(s), int(s.kept.sum()), self.discard_step(), self.discard,
                         "%d" % float(self.steps) if self.steps is not None else "?"), file=out)
        note = self.incomplete()
        if note:
            print(note, file=out)

    def short_title(self):
        name = os.path.basename(self.path)
        if self.has_vesicle:
            return (r"%s: $\lambda$=%g, $\kappa^*$=%g, $S^*$=%g, $\dot\gamma^*$=%g"
                    % (name, self.pnum("vesicle", "viscosity_contrast"),
                       self.pnum("vesicle", "bending"), self.pnum("vesicle", "reduced_area"),
                       self.pnum("vesicle", "reduced_shear_rate")))
        return "%s: %d x %d cells, dt = %g" % (name, self.cells_x, self.cells_y, self.dt)


# ----------------------------------------------------------------------------------------------
# Command line helpers

class ArgumentParser(argparse.ArgumentParser):
    """argparse's parser whose mistakes are one line that points to --help (as mpcves's own
    command line), not the usage and then the error."""

    def error(self, message):
        self.exit(2, "%s: error: %s (see %s --help)\n" % (self.prog, message, self.prog))


def _number(text):
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError("'%s' is not a number" % text)
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError("'%s' is not a finite number" % text)
    return v


def fraction(text):
    """argparse type of --discard: a finite number in [0, 1)."""
    v = _number(text)
    if not 0 <= v < 1:
        raise argparse.ArgumentTypeError("%s is not a fraction in [0, 1), such as 0.1" % text)
    return v


def positive(text):
    """argparse type: a finite number > 0."""
    v = _number(text)
    if not v > 0:
        raise argparse.ArgumentTypeError("%s is not a positive number" % text)
    return v


def nonnegative(text):
    """argparse type: a finite number >= 0."""
    v = _number(text)
    if not v >= 0:
        raise argparse.ArgumentTypeError("%s is not a number >= 0" % text)
    return v


def integer(lo, hi):
    """argparse type: an integer in [lo, hi]."""
    def check(text):
        try:
            v = int(text, 10)
        except ValueError:
            raise argparse.ArgumentTypeError("'%s' is not an integer" % text)
        if not lo <= v <= hi:
            raise argparse.ArgumentTypeError("%d is not in [%d, %d]" % (v, lo, hi))
        return v
    check.__name__ = "integer"
    return check


def parser(description, multi=False):
    p = ArgumentParser(description=description,
                       formatter_class=argparse.RawDescriptionHelpFormatter)
    if multi:
        p.add_argument("files", nargs="+", metavar="FILE.h5", help="mpcves output files")
    else:
        p.add_argument("files", nargs="+", metavar="FILE.h5",
                       help="mpcves output file(s); with several, each gets its own PNGs named "
                            "<file stem>_<name>.png unless --prefix is given")
    p.add_argument("-o", "--outdir", metavar="OUTDIR",
                   help="directory for the PNGs (default: the directory of the (first) input file)")
    p.add_argument("--prefix", default=None,
                   help="text put before each output file name (default: none for one input file)")
    p.add_argument("--discard", type=fraction, default=None, metavar="F",
                   help="leading fraction of the run left out of the statistics, in [0, 1) "
                        "(default: parameters/run discard of the file, as the C summary)")
    return p


def make_dir(d, option="-o"):
    """os.makedirs(d), or one line naming d and the option that gave it."""
    try:
        os.makedirs(d, exist_ok=True)
    except OSError as e:
        raise SystemExit("%s: cannot make the output directory (%s); give %s a directory"
                         % (d, "a file of that name exists" if os.path.exists(d) and
                            not os.path.isdir(d) else one_line(e), option))


def out_path(args, path, name, multi_inputs):
    d = args.outdir or os.path.dirname(os.path.abspath(path))
    make_dir(d)
    if args.prefix is not None:
        pre = args.prefix
    elif multi_inputs:
        pre = os.path.splitext(os.path.basename(path))[0] + "_"
    else:
        pre = ""
    return os.path.join(d, pre + name)


def each_file(args, work):
    """work(run, out) for each input file, out(name) the path of that file's PNG of that name."""
    multi = len(args.files) > 1
    for path in args.files:
        with Run(path, args.discard) as run:
            work(run, lambda name, path=path: out_path(args, path, name, multi))
        if multi:
            print()


def guarded(main):
    """Run main(); a missing dataset or parameter, or a file that cannot be read or written, ends
    with one line, not a traceback."""
    tool = os.path.basename(sys.argv[0])
    try:
        main()
    except KeyError as e:
        sys.exit("%s: %s" % (tool, e.args[0] if e.args else e))
    except OSError as e:
        name = getattr(e, "filename", None)
        sys.exit("%s: %s%s" % (tool, "%s: " % name if name else "", one_line(e)))


def setup_matplotlib():
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    plt.rcParams.update({"figure.dpi": 110, "savefig.dpi": 110, "font.size": 10,
                         "axes.grid": True, "grid.alpha": 0.3, "legend.fontsize": 8,
                         "legend.framealpha": 0.85})
    return plt


def bars(err):
    """An error-bar argument for matplotlib's errorbar: the errors with each missing one (not
    finite, or negative) as NaN, which matplotlib leaves undrawn, or None when none is left (an
    all-NaN yerr stops matplotlib itself); None stays None."""
    if err is None:
        return None
    e = np.array(err, dtype=float)
    with np.errstate(invalid="ignore"):
        bad = ~np.isfinite(e) | (e < 0)
    if bad.all():
        return None
    e[bad] = np.nan
    return e


def errorbar(ax, x, y, yerr=None, xerr=None, **kw):
    """ax.errorbar, a point without a finite error drawn without a bar (a short run has none)."""
    return ax.errorbar(x, y, bars(yerr), bars(xerr), **kw)
