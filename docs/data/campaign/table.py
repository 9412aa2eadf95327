#!/usr/bin/python3
"""Markdown table of the campaign points from the combined sweep CSV. The wall stress's eta_I is the
one to read at kappa/(kT R0) = 164.5, where the strip reads high (docs/stresslet.md); its rows there
used eta_out = 178.87 (pieces a, c) or 182.04 (d): docs/data/campaign/strip_vs_wall.py puts them at one.
The eta_out column is the one each row's eta_I used.
usage: table.py CSV"""
import csv, sys, math
if len(sys.argv) != 2:
    raise SystemExit(__doc__)
rows = list(csv.DictReader(open(sys.argv[1])))
def f(r, k, d=2):
    v = r.get(k, "")
    e = r.get(k + "_err", "")
    if not v:
        return "–"
    s = ("%." + str(d) + "f") % float(v)
    if e and e != "nan":
        s += " ± " + ("%." + str(d) + "f") % float(e)
    return s
print("| point | status | κ/(kT R0) | S* | λ | τ_c run | core-h | η_out | ⟨η_I⟩ strip | ⟨η_I⟩ wall stress | rms (1 τ_c) | ⟨Θ⟩ [rad] | σ_Θ | ⟨A⟩ | σ_cm/R0 (mean) | σ_cm/R0 (centre) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for r in rows:
    if r["status"] == "not run":
        continue
    print("| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |" % (
        r["directory"], r["status"].split(" ")[0], r["bending"], r["reduced_area"], r["viscosity_contrast"],
        ("%.1f" % float(r["tau_c_simulated"])) if r["tau_c_simulated"] else "–",
        ("%.2f" % float(r["core_hours"])) if r["core_hours"] else "–",
        ("%.2f" % float(r["eta_out"])) if r["eta_out"] else "–", f(r, "eta_I_strip"), f(r, "eta_I"), f(r, "sigma_eta_I_strip_tau_c"), f(r, "theta", 3), f(r, "sigma_theta", 3),
        f(r, "A", 4), f(r, "sigma_cm_over_R0", 3), f(r, "sigma_cm_centre_over_R0", 3)))
