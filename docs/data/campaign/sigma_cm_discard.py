#!/usr/bin/python3
"""sigma_cm of long runs against the discarded leading fraction: about the kept part's mean and
about the centre line L_y/2, with <y_cm> - L_y/2 and the time the centre of mass first comes
within 1 cell of L_y/2 (1 tau_c running mean). usage: sigma_cm_discard.py OUT.h5 [OUT.h5 ...]"""
import os, sys, numpy as np
here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "../../../tools"))
import mpcves_h5 as m
from sweep import rms_err

for path in sys.argv[1:]:
    with m.Run(path) as run:
        R0 = run.pnum("vesicle", "radius")
        half = 0.5 * run.pnum("box", "cells_y")
        s = run.series("center_of_mass", 1)
        t = s.time / run.tau_c
        y = s.value
        w = max(1, int(round(len(t) / max(t[-1] - t[0], 1e-9))))  # samples per tau_c
        smooth = np.convolve(y, np.ones(w) / w, mode="valid")
        near = np.nonzero(np.abs(smooth - half) < 1.0)[0]
        arrive = t[near[0] + w // 2] if len(near) else float("nan")
        print("%s: kappa/(kT R0) = %s, %.1f tau_c written, y0 - L_y/2 = %+.1f, within 1 cell of "
              "L_y/2 after %.1f tau_c" % (path, run.param("vesicle", "bending"), t[-1],
                                           y[0] - half, arrive))
        print("  discard  kept tau_c  <y_cm>-L_y/2   sigma_cm/R0 (mean)   (centre)")
        for f in (0.2, 0.3, 0.4, 0.5, 0.6):
            k = t >= f * t[-1]
            a, ea = rms_err(y[k])
            c, ec = rms_err(y[k], half)
            print("  %5.1f   %8.1f   %+8.2f      %.3f +- %.3f     %.3f +- %.3f"
                  % (f, t[-1] - f * t[-1], y[k].mean() - half, a / R0, ea / R0, c / R0, ec / R0))
