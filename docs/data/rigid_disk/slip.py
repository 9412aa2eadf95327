#!/usr/bin/python3
"""The slip of a rigid ring's membrane (docs/stresslet.md, "A rigid ring"), from a run with flow fields:
    build/mpcves run input/rigid_ring.ini --set run.steps=100000 --set run.fields_every=2000 -o fields3.h5
    docs/data/rigid_disk/slip.py fields3.h5          (reads fields3.fields.h5 beside it)
Prints the ring's rotation (a bead's angle about the centre) against the free disk's 0.929 gamma_dot/2,
and, around the ring's centre, the angle-averaged rotation and the strain harmonic of the tangential
velocity u_theta(r) of both fluids together: in the imposed shear u_theta = (gamma_dot/2) r (cos 2 theta - 1),
and a no-slip surface holds the strain harmonic at 0 at r = R0. Debian's /usr/bin/python3."""
import sys, h5py, numpy as np
run = sys.argv[1]
o = h5py.File(run, "r"); F = h5py.File(run[:-3] + ".fields.h5", "r")
par = lambda sec, key: float(o["parameters/" + sec].attrs[key])
lx, ly = int(par("box", "cells_x")), int(par("box", "cells_y"))
gd, dt, R0 = par("derived", "gamma_dot"), par("derived", "dt"), par("vesicle", "radius")
pos = o["particles/membrane/position/value"][:]; st = o["particles/membrane/position/step"][:]
c = pos.mean(axis=1)
ang = np.unwrap(np.arctan2(pos[:, 0, 1] - c[:, 1], pos[:, 0, 0] - c[:, 0]))
keep = st > st[-1] * 0.1
Om = np.polyfit(st[keep] * dt, ang[keep], 1)[0]
print("R0 %.3f, gamma_dot %.5g: ring Omega / (gamma_dot/2) = %.3f (a free no-slip disk: 0.929)" % (R0, gd, -Om / (gd / 2)))
fs = F["fields/step"][:]
ux, uy = F["fields/velocity_x"], F["fields/velocity_y"]
uxi, uyi = F["fields/velocity_x_inner"], F["fields/velocity_y_inner"]
do, di = F["fields/density"], F["fields/density_inner"]
X, Y = np.meshgrid(np.arange(lx) + 0.5, np.arange(ly) + 0.5, indexing="ij")
bins = np.arange(0, R0 + 4.01, 0.5)
nb = len(bins) - 1
rot, strain, cnt = np.zeros(nb), np.zeros(nb), np.zeros(nb)
for k, s in enumerate(fs):
    if s < fs[-1] * 0.1:
        continue
    cx, cy = c[np.argmin(abs(st - s))]
    dx = X - cx; dx -= lx * np.round(dx / lx); dy = Y - cy
    r = np.hypot(dx, dy); th = np.arctan2(dy, dx)
    m = do[k] + di[k]  # both fluids, mass-weighted (equal particle masses)
    vx = (do[k] * ux[k] + di[k] * uxi[k]) / np.maximum(m, 1e-9)
    vy = (do[k] * uy[k] + di[k] * uyi[k]) / np.maximum(m, 1e-9)
    ut = (-dy * vx + dx * vy) / np.maximum(r, 1e-9)
    for b in range(nb):
        sel = (r >= bins[b]) & (r < bins[b + 1]) & (m > 0)
        rot[b] += ut[sel].sum(); strain[b] += (2 * ut[sel] * np.cos(2 * th[sel])).sum(); cnt[b] += sel.sum()
print("  r/R0   <u_theta>/r / (-gamma_dot/2)   strain harmonic / ((gamma_dot/2) r)")
for b in range(nb):
    rm = 0.5 * (bins[b] + bins[b + 1])
    print("  %4.2f   %+.3f                        %+.3f" % (rm / R0, rot[b] / cnt[b] / rm / (-gd / 2),
                                                          strain[b] / cnt[b] / rm / (gd / 2)))
