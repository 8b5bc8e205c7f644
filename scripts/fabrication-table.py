#!/usr/bin/env python3
"""The fabrication table of docs/results.md: one Markdown row per build folder, from its
estimates.json and plates.json (pieces, plates, ZomeFab grams and hours, the two baselines,
savings in %, Zome parts and cost).

Usage: scripts/fabrication-table.py DIR [DIR ...]"""
import json
import os
import sys


def row(d):
    e = json.load(open(os.path.join(d, "estimates.json")))
    p = json.load(open(os.path.join(d, "plates.json")))
    z, s, i, sv = e["zomefab"], e["solid"], e["infill20"], e["summary"]
    zome = e["zome"]
    return ("| {name} | {pieces} (≥ {pb}) | {plates} (≥ {plb}) | {zg:.0f} g ({zs:.0f} support) / {zh:.1f} h | {sg:.0f} g / {sh:.1f} h | "
            "{ig:.0f} g / {ih:.1f} h | {vsf:.0f} % / {vsh:.0f} % | {vif:.0f} % / {vih:.0f} % | {balls} + {struts}, ${zc:.2f} |{note}").format(
        name=os.path.basename(os.path.normpath(d)), pieces=z["parts"], pb=p.get("pieces_lower_bound", "?"), plates=len(p["plates"]),
        plb=p.get("plates_lower_bound", "?"), zg=z["filament_g"], zs=z["support_g"], zh=z["hours"], sg=s["filament_g"], sh=s["hours"],
        ig=i["filament_g"], ih=i["hours"], vsf=sv["vs_solid"]["filament_pct"], vsh=sv["vs_solid"]["hours_pct"],
        vif=sv["vs_infill20"]["filament_pct"], vih=sv["vs_infill20"]["hours_pct"], balls=zome["balls"], struts=zome["struts"],
        zc=zome["parts_usd"], note="" if e.get("complete") else " incomplete |")


print("| build | pieces | plates | ZomeFab | solid | 20 % infill | saved vs solid (filament / hours) | saved vs 20 % | Zome parts |")
print("|---|---|---|---|---|---|---|---|---|")
for d in sys.argv[1:]:
    print(row(d))
