#!/usr/bin/python3
"""Puts the finished points of the kappa = 164.5 half of campaign piece (d), rerun as its own sweep
(kappa164: input/paper_kappa_lambda.sweep with the kappa = 65.8 line dropped, so that its point k is
kappa_lambda's point 24 + k), into the campaign's CSV, checking that the two rows name the same
overrides (in any order).
usage: merge_kappa164.py KAPPA164_CSV CAMPAIGN_CSV   (the first from tools/sweep.py kappa164 --csv)"""
import csv, sys

def main():
    if len(sys.argv) != 3:
        raise SystemExit(__doc__)
    new = list(csv.DictReader(open(sys.argv[1], newline="")))
    with open(sys.argv[2], newline="") as f:
        reader = csv.DictReader(f)
        fields, rows = reader.fieldnames, list(reader)
    at = {r["directory"]: r for r in rows}
    merged = 0
    for r in new:
        if r["status"] != "finished":
            continue
        name = "kappa_lambda/p%04d" % (24 + int(r["directory"][1:]))
        old = at.get(name)
        # the same overrides in any order (the sweep file of 2026-12-25 09:49 lists bending first)
        if old is None or sorted(old["overrides"].split()) != sorted(r["overrides"].split()):
            raise SystemExit("%s: no row %s with the overrides '%s'" % (sys.argv[2], name, r["overrides"]))
        for k in fields:
            if k not in ("id", "directory", "overrides"):  # the old text: one order down the CSV
                old[k] = r.get(k, "")
        merged += 1
    with open(sys.argv[2], "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print("%s: %d finished points of %s merged" % (sys.argv[2], merged, sys.argv[1]))

if __name__ == "__main__":
    main()
