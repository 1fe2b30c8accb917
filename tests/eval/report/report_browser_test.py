#!/usr/bin/env python3
"""Reports opened in headless Chromium (issue 19).

usage: report_browser_test.py REPORT_FIXTURE FFDTB WORKDIR

Writes the fake run, sweep and gate folders with their reports (REPORT_FIXTURE), runs one short
real episode with video through `ffdtb run` (its report embeds frames from the H.264 video and
plays the video itself), and checks every page with report_browser_check.py: broken images,
videos the browser cannot play, console errors and empty tables fail. Screenshots are left in
WORKDIR/screenshots/ for a person to look at.

Chromium absent: skipped (exit 77) unless CI is set, where it fails.
"""
import os
import shutil
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CHECK = os.path.join(HERE, "report_browser_check.py")

# One tree, the oracle, one fruit, 12 s: the vehicle is mid-attempt or done, with video.
TINY_RUN = """version: 1
name: tiny_video
scene: {type: orchard, overrides: ["orchard.rows=1", "orchard.trees_per_row=1",
        "orchard.background_trees=0", "fruit.max_pickable=20"]}
detector: {name: oracle}
task: {target_fruit: 1, time_limit: 12}
episodes: {seeds: [1]}
record: {video: true, ground_truth_every: 3}
"""


def run(args):
    print("+ " + " ".join(args), flush=True)
    subprocess.run(args, check=True)


def main():
    if len(sys.argv) != 4:
        print(__doc__, file=sys.stderr)
        return 2
    fixture, ffdtb, work = sys.argv[1:]
    if not any(shutil.which(n) for n in ("chromium", "chromium-browser", "google-chrome")):
        if os.environ.get("CI"):
            print("report_browser_test: chromium not installed but CI is set; "
                  "scripts/install_deps.sh installs it", file=sys.stderr)
            return 1
        print("report_browser_test: SKIPPED: chromium not installed "
              "(apt-get install chromium, or scripts/install_deps.sh)")
        return 77
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(os.path.join(work, "screenshots"))
    run([fixture, os.path.join(work, "fake")])
    scenario = os.path.join(work, "tiny_video.yaml")
    with open(scenario, "w") as f:
        f.write(TINY_RUN)
    run([ffdtb, "run", scenario, "--out", os.path.join(work, "runs")])

    pages = {
        "fake_run": (os.path.join(work, "fake", "run", "report.html"), 6),
        "fake_sweep": (os.path.join(work, "fake", "sweep", "report.html"), 40),
        "fake_gate": (os.path.join(work, "fake", "gate", "report.html"), 4),
        "video_run": (os.path.join(work, "runs", "tiny_video", "report.html"), 1),
    }
    failed = []
    for name, (page, rows) in pages.items():
        shot = os.path.join(work, "screenshots", name + ".png")
        code = subprocess.run([sys.executable, CHECK, page, shot, "--min-rows", str(rows)]).returncode
        if code != 0:
            failed.append(name)
    with open(pages["video_run"][0]) as f:
        html = f.read()
    if "<video" not in html:
        print("report_browser_test: the real run's report has no video element", file=sys.stderr)
        failed.append("video_run (no <video>)")
    if failed:
        print("report_browser_test: FAILED: " + ", ".join(failed), file=sys.stderr)
        return 1
    print("report_browser_test: all pages passed; screenshots in " +
          os.path.join(work, "screenshots"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
