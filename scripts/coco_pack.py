#!/usr/bin/env python3
"""The GPU machine's twin of `ffdtb coco-fit IN --out OUT --fit tiles --format packed`.

The bare GPU machine has no OpenCV for C++ (so its ffdtb cannot decode JPEG photos) but its Python
has numpy, cv2 and safetensors. This writes the same packed training file as eval/cli_coco_fit.cc:
windows of the output size at the photo's own scale (scaled up only when smaller) covering each
photo, evenly spaced; a box keeps its clipped part when at least half of it is inside the window,
and is left out otherwise. scripts/device_train.sh uses it for real_apples/train; the box counts
it prints equal coco-fit's on the same folder (docs/results.md, "Real photos").

Usage: coco_pack.py COCO_FOLDER OUT/data.safetensors [--size 320x256]
"""
import argparse
import json
import math
import os
import sys

import cv2
import numpy as np
from safetensors.numpy import save_file

KEEP_FRACTION = 0.5


def windows(w, h, out_w, out_h):
    s = max(1.0, out_w / w, out_h / h)
    sw, sh = max(out_w, round(w * s)), max(out_h, round(h * s))

    def starts(scaled, out):
        n = (scaled + out - 1) // out
        return [0] if n == 1 else [int(math.floor(k * (scaled - out) / (n - 1.0) + 0.5)) for k in range(n)]

    return sw, sh, [(x, y) for y in starts(sh, out_h) for x in starts(sw, out_w)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("coco")
    ap.add_argument("out")
    ap.add_argument("--size", default="320x256")
    a = ap.parse_args()
    out_w, out_h = (int(v) for v in a.size.split("x"))
    gt = json.load(open(os.path.join(a.coco, "annotations.json")))
    by_image = {}
    for ann in gt["annotations"]:
        by_image.setdefault(ann["image_id"], []).append(ann)
    images, boxes, box_image = [], [], []
    kept = cut = 0
    for im in sorted(gt["images"], key=lambda i: i["id"]):
        path = os.path.join(a.coco, im["file_name"])
        bgr = cv2.imread(path, cv2.IMREAD_COLOR)
        if bgr is None:
            sys.exit(f"coco_pack: cannot read {path}")
        h, w = bgr.shape[:2]
        sw, sh, wins = windows(w, h, out_w, out_h)
        if (sw, sh) != (w, h):
            bgr = cv2.resize(bgr, (sw, sh), interpolation=cv2.INTER_LINEAR)
        sx, sy = sw / w, sh / h
        for x, y in wins:
            rgb = cv2.cvtColor(bgr[y:y + out_h, x:x + out_w], cv2.COLOR_BGR2RGB)
            for ann in by_image.get(im["id"], []):
                bx, by, bw, bh = ann["bbox"]
                m = (bx * sx - x, by * sy - y, (bx + bw) * sx - x, (by + bh) * sy - y)
                c = (min(max(m[0], 0), out_w), min(max(m[1], 0), out_h),
                     min(max(m[2], 0), out_w), min(max(m[3], 0), out_h))
                if c[2] <= c[0] or c[3] <= c[1]:
                    continue
                if (c[2] - c[0]) * (c[3] - c[1]) >= KEEP_FRACTION * (m[2] - m[0]) * (m[3] - m[1]):
                    boxes.append(c)
                    box_image.append(len(images))
                    kept += 1
                else:
                    cut += 1
            images.append(np.ascontiguousarray(rgb))
    tensors = {
        "images": np.stack(images).astype(np.uint8),
        "boxes": np.array(boxes, dtype=np.float32).reshape(-1, 4),
        "box_image": np.array(box_image, dtype=np.int32),
        "box_instance": np.zeros(len(box_image), dtype=np.int32),
    }
    os.makedirs(os.path.dirname(os.path.abspath(a.out)), exist_ok=True)
    save_file(tensors, a.out + ".tmp", metadata={"format": "ffd-dataset", "format_version": "1"})
    os.replace(a.out + ".tmp", a.out)
    print(f"wrote    {a.out}: {len(images)} images from {len(gt['images'])} (tiles, {out_w}x{out_h}), "
          f"{kept} boxes kept, {cut} cut below 50 %")


if __name__ == "__main__":
    main()
