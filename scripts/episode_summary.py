#!/usr/bin/env python3
"""Totals over episode folders written by `ffdtb episode --out`: attempts, truth successes,
picked, mission outcomes and the real-time factor of each stage (simulated time / wall time).

Usage: scripts/episode_summary.py OUT_DIR [OUT_DIR ...]   (searched for */episode.json)
"""
import collections
import json
import pathlib
import sys


def main(dirs):
    files = sorted(p for d in dirs for p in pathlib.Path(d).rglob("episode.json"))
    if not files:
        sys.exit(f"episode_summary: no episode.json under {' '.join(dirs)}")
    attempts = successes = picked = 0
    outcomes = collections.Counter()
    retried = collections.Counter()
    skipped = 0
    stage_wall = collections.Counter()
    sim = wall = 0.0
    for f in files:
        e = json.loads(f.read_text())
        n = len(e["attempts"])
        attempts += n
        successes += e["successes"]
        picked += e["picked"]
        outcomes.update(e["outcome_counts"])
        retried.update(e.get("retried_outcomes", {}))
        skipped += e.get("skipped_unreachable", 0)
        sim += e["sim_time"]
        wall += e["wall_time"]
        for name, s in e["stages"].items():
            stage_wall[name] += s["wall_s"]
        print(f"{e['scene']:8s} seed {e['seed']:>7}  {n} attempts  {e['successes']} successes  "
              f"end {e['end']:13s} {e['sim_time']:6.1f} s sim  {e['wall_time']:6.1f} s wall")
    rate = 100.0 * successes / attempts if attempts else 0.0
    print(f"total: {len(files)} episodes, {attempts} attempts, {successes} successes ({rate:.1f} %), "
          f"{picked} picked")
    print("mission outcomes: " + ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items())))
    print(f"fruit skipped as unreachable before an attempt: {skipped}; retried within attempts: "
          + (", ".join(f"{k} {v}" for k, v in sorted(retried.items())) or "none"))
    print(f"{sim:.1f} s simulated in {wall:.1f} s wall: real-time factor {sim / wall:.2f}")
    for name, s in stage_wall.items():
        print(f"  {name:8s} {s:8.1f} s  {100 * s / wall:5.1f} %  real-time factor "
              f"{sim / s if s else float('inf'):8.2f}")


if __name__ == "__main__":
    main(sys.argv[1:] or ["out/episodes"])
