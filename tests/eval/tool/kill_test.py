#!/usr/bin/env python3
"""Kill tests: `ffdtb run -j 2` and a sharded `ffdtb sweep`, killed with SIGKILL at random
moments and resumed each time, end with the files an uninterrupted run writes: no episode lost,
none duplicated, the summary the same (wall-clock fields aside). One SIGINT stops after the
episodes in flight with exit 130, a summary of what finished and the resume hint.

usage: kill_test.py FFDTB_BINARY WORK_DIR [ROUNDS]
"""
import json
import os
import random
import shutil
import signal
import subprocess
import sys
import time

SCENARIO = """version: 1
name: kill
scene: {type: orchard, overrides: ["orchard.rows=1", "orchard.trees_per_row=1",
        "orchard.background_trees=0", "fruit.max_pickable=20"]}
detector: {name: oracle}
task: {target_fruit: 1, time_limit: 2}
episodes: {seeds: [1, 2, 3, 4, 5, 6]}
record: {ground_truth_every: 6}
"""
SWEEP = """version: 1
name: kill_sweep
base: kill.yaml
axes: {sensor.gaussian_noise: [0, 6]}
seeds: [1, 2, 3]
"""
WALL_CLOCK = ("detector_latency_ms", "stage_seconds", "real_time_factor")


def run(cmd, **kw):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, **kw)


def summary(folder):
    with open(os.path.join(folder, "summary.json")) as f:
        j = json.load(f)
    for key in WALL_CLOCK:
        j.pop(key, None)
    return j


def lines_per_id(path):
    counts = {}
    with open(path) as f:
        for line in f:
            if line.endswith("\n") and line.strip():
                i = json.loads(line)["id"]
                counts[i] = counts.get(i, 0) + 1
    return counts


def kill_rounds(cmd, rounds, rng, what):
    """Starts `cmd`, SIGKILLs it after a random delay, `rounds` times; returns kills that hit."""
    hits = 0
    for r in range(rounds):
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        delay = rng.uniform(0.3, 4.0)
        try:
            proc.wait(timeout=delay)
            print(f"{what} round {r}: finished before the kill at {delay:.2f} s")
        except subprocess.TimeoutExpired:
            proc.send_signal(signal.SIGKILL)
            proc.wait()
            hits += 1
            print(f"{what} round {r}: SIGKILL at {delay:.2f} s")
    return hits


def main():
    ffdtb, work = sys.argv[1], sys.argv[2]
    rounds = int(sys.argv[3]) if len(sys.argv) > 3 else 5
    rng = random.Random(16)  # explicit seed: the same kill moments every run
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    scenario = os.path.join(work, "kill.yaml")
    with open(scenario, "w") as f:
        f.write(SCENARIO)
    failures = []

    def check(ok, message):
        if not ok:
            failures.append(message)
            print("FAIL:", message)

    # ffdtb run: reference, then killed and resumed.
    ref = run([ffdtb, "run", scenario, "--out", os.path.join(work, "ref"), "-j", "2"])
    check(ref.returncode == 0, "reference run: " + ref.stdout[-2000:])
    killed_out = os.path.join(work, "killed")
    cmd = [ffdtb, "run", scenario, "--out", killed_out, "-j", "2"]
    hits = kill_rounds(cmd, rounds, rng, "run")
    final = run(cmd)
    check(final.returncode == 0, "resumed run: " + final.stdout[-2000:])
    a, b = os.path.join(work, "ref", "kill"), os.path.join(killed_out, "kill")
    check(summary(a) == summary(b), "summary.json differs from the uninterrupted run's")
    for name in ("detections.json", "ground_truth.json", "attempts.jsonl"):
        with open(os.path.join(a, name)) as fa, open(os.path.join(b, name)) as fb:
            check(fa.read() == fb.read(), name + " differs from the uninterrupted run's")
    counts = lines_per_id(os.path.join(b, "episodes.jsonl"))
    check(sorted(counts) == [f"s{s}" for s in range(1, 7)], f"episodes logged: {sorted(counts)}")
    check(all(n == 1 for n in counts.values()), f"an episode logged twice: {counts}")
    # common/file_io.h's temporaries: ".<name>.tmp.<pid>.<n>" (and any older "<name>.tmp").
    leftovers = [n for n in os.listdir(b) if ".tmp." in n or n.endswith(".tmp")]
    check(not leftovers, f"temporary files left: {leftovers}")

    # SIGINT: stops after the episodes in flight, summary of what finished, exit 130.
    int_out = os.path.join(work, "interrupted")
    proc = subprocess.Popen([ffdtb, "run", scenario, "--out", int_out, "-j", "2"],
                            stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    # Only once the run has written something: its stop handlers are installed by then (a SIGINT
    # before them ends the process as the default action does, nothing written; under ASan the
    # start alone took more than the 1 s this test once waited).
    first = proc.stdout.read(1)
    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate()
    out = first + out
    if proc.returncode == 130:
        check("run the same command again to resume" in out, "no resume hint: " + out[-1000:])
        done = summary(os.path.join(int_out, "kill"))["episodes"]
        check(0 <= done < 6, f"interrupted summary counts {done} episodes")
        resumed = run([ffdtb, "run", scenario, "--out", int_out, "-j", "2"])
        check(resumed.returncode == 0, "resume after SIGINT: " + resumed.stdout[-1000:])
        check(summary(os.path.join(int_out, "kill")) == summary(a), "SIGINT + resume differs")
    else:
        check(proc.returncode == 0, f"SIGINT gave exit {proc.returncode}: {out[-1000:]}")

    # A sharded sweep: two shards, each killed and resumed, then merged.
    sweep = os.path.join(work, "kill_sweep.yaml")
    with open(sweep, "w") as f:
        f.write(SWEEP)
    ref_sweep = run([ffdtb, "sweep", sweep, "--out", os.path.join(work, "sweep_ref"), "-j", "2",
                     "--no-plots"])
    check(ref_sweep.returncode == 0, "reference sweep: " + ref_sweep.stdout[-2000:])
    sweep_out = os.path.join(work, "sweep_killed")
    for shard in ("0/2", "1/2"):
        cmd = [ffdtb, "sweep", sweep, "--out", sweep_out, "--shard", shard, "-j", "2", "--no-merge"]
        hits += kill_rounds(cmd, max(1, rounds // 2), rng, "sweep shard " + shard)
        r = run(cmd)
        check(r.returncode == 0, f"shard {shard}: " + r.stdout[-2000:])
    merged = run([ffdtb, "sweep", sweep, "--out", sweep_out, "--merge-only", "--no-plots"])
    check(merged.returncode == 0, "merge: " + merged.stdout[-2000:])
    check("merged         6 of 6 runs (0 duplicates, 0 stale lines left out)" in merged.stdout,
          "merge counts: " + merged.stdout[-500:])
    with open(os.path.join(work, "sweep_ref", "sweep.csv")) as fa, \
            open(os.path.join(sweep_out, "sweep.csv")) as fb:
        check(fa.read() == fb.read(), "sweep.csv differs from the uninterrupted sweep's")
    for shard in ("0-of-2", "1-of-2"):
        counts = lines_per_id(os.path.join(sweep_out, f"results-{shard}.jsonl"))
        check(all(n == 1 for n in counts.values()), f"shard {shard} logged a run twice: {counts}")

    print(f"kill_test: {hits} kills hit a running process, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
