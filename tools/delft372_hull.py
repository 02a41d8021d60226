#!/usr/bin/env python3
"""Write scenarios/hulls/delft372.json from the DELFT 372 offsets (tests/data/delft372/).

Sections: offsets.csv (23 wetted stations of one demihull, van 't Veer 1998, TU Delft SHL
report 1130 p. 14), converted to the hull-file layout (half-breadth points from the keel to the
waterline, z above the base, design waterline 0.15 m above the base). Bow: the stem profile of
offsets_raw_table.csv (x_table 14.0 / 14.5 / 15.0 at z_table 0.6 / 1.018 / 1.525) gives the keel
depth at x = 2.90 m and 2.95 m and the stem's waterline crossing (x = 2.9975 m); those sections
are V-shaped like the last tabulated station (x = 2.85 m), with the waterline half breadth
falling linearly from its value at 2.85 m to zero at the stem.

Particulars of report 1129 Table 1.1: mass 87.07 kg, LCG 1.41 m forward of the transom,
k_yy 0.782 m, centre spacing 0.70 m. Standard library only.
"""
import csv
import json
import os

HERE = os.path.dirname(os.path.abspath(__file__))
DATA = os.path.join(HERE, "..", "tests", "data", "delft372")
OUT = os.path.join(HERE, "..", "scenarios", "hulls", "delft372.json")
T = 0.15  # design waterline above the base [m]


def rows(name):
    with open(os.path.join(DATA, name)) as f:
        return list(csv.DictReader(line for line in f if not line.startswith("#")))


def main():
    stations = {}
    for r in rows("offsets.csv"):
        x = float(r["x_m"])
        y = float(r["y_m"])
        if y < 0.0:
            continue
        stations.setdefault(x, set()).add((y, float(r["z_down_m"])))
    out = []
    for x in sorted(stations):
        pts = sorted(stations[x], key=lambda p: (-p[1], p[0]))  # keel (deepest) first
        out.append({"x_m": round(x, 6),
                    "points_m": [[round(y, 6), round(T - z, 6)] for (y, z) in pts]})
    # stem profile (x_table, z_table) -> (x_m, depth below the waterline)
    prof = [(float(r["x_table"]), float(r["z_table"])) for r in rows("offsets_raw_table.csv")
            if r["kind"] == "bow_profile"]
    prof = [((xt + 15.0) * 0.1, (1.5 - zt) * 0.1) for xt, zt in prof]
    prof.sort()
    # waterline crossing of the stem, linear between the profile points either side
    (xa, da), (xb, db) = [p for p in prof if p[1] > 0][-1], [p for p in prof if p[1] <= 0][0]
    x_stem = xa + da / (da - db) * (xb - xa)
    last = out[-1]
    x_last = last["x_m"]
    y_last = max(p[0] for p in last["points_m"])
    for x, depth in prof:
        if x_last < x < x_stem:
            w = y_last * (x_stem - x) / (x_stem - x_last)
            out.append({"x_m": round(x, 6),
                        "points_m": [[0.0, round(T - depth, 6)], [round(w, 6), T]]})
    out.append({"x_m": round(x_stem, 6), "points_m": [[0.0, T]]})
    hull = {
        "name": "DELFT 372 catamaran (model, 3 m)",
        "notes": ("van 't Veer (1998), TU Delft Ship Hydromechanics Laboratory reports 1129 and "
                  "1130: offsets of report 1130 p. 14 (one demihull, 23 wetted stations, "
                  "tests/data/delft372/offsets.csv) with the stem profile of the same table "
                  "(sections at x = 2.90, 2.95 m and the stem at the waterline, x = 2.9975 m; "
                  "written by tools/delft372_hull.py). x from the transom (aft perpendicular), "
                  "z above the base, design waterline 0.15 m. Particulars of report 1129 "
                  "Table 1.1: L_pp 3.00 m, demihull beam 0.24 m, centre spacing 0.70 m, "
                  "draught 0.15 m, displacement 87.07 kg in fresh water, LCG 1.41 m forward of "
                  "the transom, KG 0.34 m, k_yy 0.782 m; dry transom (keel 3 mm below the "
                  "waterline). The offsets displace 86.5 kg (-0.7 %); the report's mass is "
                  "used for the motions."),
        "demihull": {"type": "offsets", "draught_m": T, "stations": out},
        "spacing_m": 0.70,
        "mass_kg": 87.07,
        "lcg_m": 1.41,
        "kyy_m": 0.782,
    }
    with open(OUT, "w") as f:
        json.dump(hull, f, indent=1)
        f.write("\n")
    print(f"wrote {OUT}: {len(out)} stations, stem at x = {x_stem:.4f} m")


if __name__ == "__main__":
    main()
