#!/usr/bin/env python3
"""Two detectors on the same episodes, side by side: for every (scene, seed) found under both
folders, each one's attempt outcomes, successes (truth), fruit passed over as unreachable, the
tracked target's error at selection and the time per success; then totals. Used for FFD against
the oracle on the same seeds (controller/README.md, "FFD beside the oracle").

Usage: scripts/compare_episodes.py A_DIR B_DIR [--names A B]   (searched for */episode.json)
"""
import argparse
import json
import pathlib
import statistics
import sys


def load(folder):
    episodes = {}
    for f in sorted(pathlib.Path(folder).rglob("episode.json")):
        e = json.loads(f.read_text())
        episodes[(e["scene"], e["seed"])] = e
    if not episodes:
        sys.exit(f"compare_episodes: no episode.json under {folder}")
    return episodes


def short(outcome):
    return {"success": "S", "lost_track": "L", "missed_grasp": "M", "slipped": "P",
            "unreachable": "U", "timeout": "T", "collision": "C", "no_detection": "N",
            "stem_not_broken": "B", "crash": "X"}.get(outcome, "?")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a")
    ap.add_argument("b")
    ap.add_argument("--names", nargs=2, default=None)
    args = ap.parse_args()
    names = args.names or [pathlib.Path(args.a).name, pathlib.Path(args.b).name]
    a, b = load(args.a), load(args.b)
    common = sorted(set(a) & set(b))
    if not common:
        sys.exit("compare_episodes: no (scene, seed) in both folders")
    print("outcomes per attempt: S success, L lost_track, M missed_grasp, P slipped, "
          "U unreachable, T timeout, C collision, N no_detection, B stem_not_broken")
    print(f"{'scene':8s} {'seed':>7}  {names[0]:>12s} {names[1]:>12s}  skipped {names[0]}/{names[1]}")
    tot = {n: {"attempts": 0, "successes": 0, "skipped": 0, "errors": [], "durations": [],
               "outcomes": {}, "latency": [], "detect_rtf": []} for n in names}
    for key in common:
        row = []
        for n, e in zip(names, (a[key], b[key])):
            t = tot[n]
            t["attempts"] += len(e["attempts"])
            t["successes"] += e["successes"]
            t["skipped"] += e.get("skipped_unreachable", 0)
            for at in e["attempts"]:
                t["outcomes"][at["outcome"]] = t["outcomes"].get(at["outcome"], 0) + 1
                if at.get("fruit", -1) >= 0:
                    t["errors"].append(1000 * at["target_error"])
                if at["success"]:
                    t["durations"].append(at["end_time"] - at["start_time"])
            t["latency"].append(e["detector_latency_ms"]["mean"]
                                if isinstance(e["detector_latency_ms"], dict)
                                else e["detector_latency_ms"])
            row.append("".join(short(at["outcome"]) for at in e["attempts"]))
        print(f"{key[0]:8s} {key[1]:>7}  {row[0]:>12s} {row[1]:>12s}  "
              f"{a[key].get('skipped_unreachable', 0)}/{b[key].get('skipped_unreachable', 0)}")
    print()
    for n in names:
        t = tot[n]
        rate = 100.0 * t["successes"] / t["attempts"] if t["attempts"] else 0.0
        err = (f"median {statistics.median(t['errors']):.1f} mm, 90th pct "
               f"{sorted(t['errors'])[int(0.9 * (len(t['errors']) - 1))]:.1f} mm"
               if t["errors"] else "n/a")
        dur = f"{statistics.mean(t['durations']):.1f} s" if t["durations"] else "n/a"
        outcomes = ", ".join(f"{k} {v}" for k, v in sorted(t["outcomes"].items()))
        print(f"{n}: {t['successes']} / {t['attempts']} successes ({rate:.1f} %); outcomes "
              f"{outcomes}; skipped unreachable {t['skipped']}; target error at selection {err}; "
              f"time per success {dur}; detector latency {statistics.mean(t['latency']):.1f} ms")


if __name__ == "__main__":
    main()
