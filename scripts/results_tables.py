#!/usr/bin/env python3
"""Markdown tables for docs/results.md from the files `scripts/device_train.sh finish` bundles.

usage: scripts/results_tables.py RESULTS_DIR   (the unpacked results/ folder of results.tgz)
Each NAME_TEST.eval.json is `ffdtb eval-detections --out` of run NAME on test set TEST; each
NAME.train_log.jsonl is the trainer's per-iteration log. Numbers are printed as measured."""
import json
import os
import statistics
import sys

PAPER_CROSS = {  # Table "Detection performance", AP / AP_S / AP_M / AP_L in percent
    ("tree", "tree_test"): (51.1, 28.6, 51.7, 65.7), ("tree", "harvest_test"): (36.8, 17.2, 42.2, None),
    ("harvest", "tree_test"): (30.2, 23.5, 34.6, 19.1), ("harvest", "harvest_test"): (46.6, 31.0, 52.1, None),
    ("both", "tree_test"): (53.9, 23.1, 55.2, 67.4), ("both", "harvest_test"): (49.1, 31.4, 54.2, None),
}
PAPER_SYNTH = {"abl_colour_scale": (0.08, 0.05, 0.2), "abl_mirror": (8.1, 0.9, 14.7),
               "abl_rotate": (13.6, 6.3, 15.6), "abl_synthesis": (46.6, 31.0, 52.1),
               "abl_synthesis_only": (45.1, 34.8, 49.2)}
PAPER_TILE = {"tile16": ("3.1M", 1600, 14, 45.3), "abl_synthesis": ("3.4M", 800, 11, 46.6),
              "tile64": ("6.5M", 400, 13, 10.3)}


def load(d, name, test):
    p = os.path.join(d, f"{name}_{test}.eval.json")
    if not os.path.exists(p):
        return None
    return json.load(open(p))["summary"]


def pct(x):
    return "n/a" if x is None or x < 0 else f"{100 * x:.1f}"


def paper(x):
    return "-" if x is None else f"{x}"


def train_stats(d, name):
    p = os.path.join(d, f"{name}.train_log.jsonl")
    if not os.path.exists(p):
        return None
    rows = [json.loads(l) for l in open(p) if l.strip()]
    steps = [r["step_ms"] for r in rows[10:]] or [r["step_ms"] for r in rows]
    return {"iterations": rows[-1]["iteration"], "step_ms": statistics.median(steps),
            "val_ap50": next((r["val_ap50"] for r in reversed(rows) if "val_ap50" in r), None)}


def main():
    d = sys.argv[1]
    print("### Cross-dataset (paper Table: E1 / E2 / E3)\n")
    print("| trained on | tested on | AP | AP50 | AP_S | AP_M | AP_L | paper AP / AP_S / AP_M / AP_L |")
    print("|---|---|---|---|---|---|---|---|")
    for name, label in (("tree", "D_t (tree)"), ("harvest", "D_h (harvest)"), ("both", "D_t + D_h")):
        for test in ("tree_test", "harvest_test"):
            s = load(d, name, test)
            if s is None:
                continue
            p = PAPER_CROSS[(name, test)]
            print(f"| {label} | {test} | {pct(s['AP'])} | {pct(s['AP50'])} | {pct(s['AP_S'])} | "
                  f"{pct(s['AP_M'])} | {pct(s['AP_L'])} | {' / '.join(paper(v) for v in p)} |")
    print("\n### Scene synthesis and augmentation (150 harvest images, test on harvest_test)\n")
    print("| run | colour | scale+shift | mirror | rotate | synthesis | AP | AP_S | AP_M | paper AP / AP_S / AP_M |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    flags = {"abl_colour_scale": "x x . . .", "abl_mirror": "x x x . .", "abl_rotate": "x x x x .",
             "abl_synthesis": "x x x x x", "abl_synthesis_only": ". . . . x"}
    for name, f in flags.items():
        s = load(d, name, "harvest_test")
        if s is None:
            continue
        marks = " | ".join("yes" if c == "x" else "" for c in f.split())
        print(f"| {name} | {marks} | {pct(s['AP'])} | {pct(s['AP_S'])} | {pct(s['AP_M'])} | "
              f"{' / '.join(paper(v) for v in PAPER_SYNTH[name])} |")
    print("\n### Tile size and CCGC gate (150 harvest images, full recipe)\n")
    print("| run | tile | AP | AP_S | AP_M | train step (ms, median) | paper params / N_q / runtime / AP |")
    print("|---|---|---|---|---|---|---|")
    for name, tile in (("tile16", 16), ("abl_synthesis", 32), ("tile64", 64), ("softmax", "32, softmax")):
        s, t = load(d, name, "harvest_test"), train_stats(d, name)
        if s is None:
            continue
        p = PAPER_TILE.get(name, ("-", "-", "-", 10.0 if name == "softmax" else "-"))
        print(f"| {name} | {tile} | {pct(s['AP'])} | {pct(s['AP_S'])} | {pct(s['AP_M'])} | "
              f"{t['step_ms']:.1f} | {' / '.join(str(v) for v in p)} |")
    print("\n### Training runs\n")
    print("| run | iterations | median step (ms) | last val AP50 |")
    print("|---|---|---|---|")
    for f in sorted(os.listdir(d)):
        if f.endswith(".train_log.jsonl"):
            name = f[: -len(".train_log.jsonl")]
            t = train_stats(d, name)
            print(f"| {name} | {t['iterations']} | {t['step_ms']:.1f} | {pct(t['val_ap50'])} |")


if __name__ == "__main__":
    main()
