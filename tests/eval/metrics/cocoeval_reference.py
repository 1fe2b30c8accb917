#!/usr/bin/env python3
"""Cross-check of `ffdtb eval-detections` against COCOeval, transliterated.

pycocotools cannot be installed here, so this is a line-by-line port of COCOeval (evaluate,
evaluateImg, accumulate, summarize for iouType 'bbox', pycocotools 2.0) and maskApi's bbIou to
plain Python (no numpy): Python floats are IEEE doubles, sorted() is stable like mergesort,
bisect_left is searchsorted(side='left'), and np.mean is numpy's pairwise summation. It generates
seeded random COCO files (ties, crowds, empty images, area on bucket boundaries), runs the tool
with --sizes coco --pycocotools-headline --pycocotools-ignore and compares the 12 stats.

usage: cocoeval_reference.py FFDTB_BINARY WORK_DIR [GT_JSON DT_JSON]
"""
import bisect
import json
import os
import random
import subprocess
import sys

EPS = 2.220446049250313e-16  # np.spacing(1)


def linspace(start, stop, num):
    step = (stop - start) / (num - 1)
    y = [i * step + start for i in range(num)]
    y[-1] = stop
    return y


def pairwise_sum(a):
    n = len(a)
    if n < 8:
        res = 0.0
        for v in a:
            res += v
        return res
    if n <= 128:
        r = list(a[:8])
        i = 8
        while i < n - (n % 8):
            for j in range(8):
                r[j] += a[i + j]
            i += 8
        res = ((r[0] + r[1]) + (r[2] + r[3])) + ((r[4] + r[5]) + (r[6] + r[7]))
        while i < n:
            res += a[i]
            i += 1
        return res
    n2 = n // 2
    n2 -= n2 % 8
    return pairwise_sum(a[:n2]) + pairwise_sum(a[n2:])


def bb_iou(dt, gt, iscrowd):
    o = [[0.0] * len(gt) for _ in dt]
    for g, G in enumerate(gt):
        ga = G[2] * G[3]
        for d, D in enumerate(dt):
            da = D[2] * D[3]
            w = min(D[2] + D[0], G[2] + G[0]) - max(D[0], G[0])
            if w <= 0:
                continue
            h = min(D[3] + D[1], G[3] + G[1]) - max(D[1], G[1])
            if h <= 0:
                continue
            i = w * h
            u = da if iscrowd[g] else da + ga - i
            o[d][g] = i / u
    return o


class CocoEval:
    def __init__(self, gt, dts, max_dets):
        self.iou_thrs = linspace(0.5, 0.95, 10)
        self.rec_thrs = linspace(0.0, 1.0, 101)
        self.max_dets = max_dets
        self.area_rng = [[0 ** 2, 1e5 ** 2], [0 ** 2, 32 ** 2], [32 ** 2, 96 ** 2], [96 ** 2, 1e5 ** 2]]
        self.area_lbl = ['all', 'small', 'medium', 'large']
        self.img_ids = sorted(im['id'] for im in gt['images'])
        self.cat_ids = sorted(c['id'] for c in gt['categories'])
        cats = set(self.cat_ids)
        self.gts, self.dts = {}, {}
        for a in gt['annotations']:
            a = dict(a)
            a['ignore'] = 'iscrowd' in a and a['iscrowd']  # COCOeval overwrites 'ignore'
            self.gts.setdefault((a['image_id'], a['category_id']), []).append(a)
        for i, d in enumerate(dts):  # loadRes
            d = dict(d)
            d['area'] = d['bbox'][2] * d['bbox'][3]
            d['id'] = i + 1
            d['iscrowd'] = 0
            if d['category_id'] in cats:
                self.dts.setdefault((d['image_id'], d['category_id']), []).append(d)

    def compute_iou(self, img, cat):
        gt = self.gts.get((img, cat), [])
        dt = self.dts.get((img, cat), [])
        if len(gt) == 0 and len(dt) == 0:
            return []
        dt = sorted(dt, key=lambda d: -d['score'])[:self.max_dets[-1]]
        if not gt or not dt:
            return []
        return bb_iou([d['bbox'] for d in dt], [g['bbox'] for g in gt], [int(g['iscrowd']) for g in gt])

    def evaluate_img(self, img, cat, a_rng, max_det, ious):
        gt = self.gts.get((img, cat), [])
        dt = self.dts.get((img, cat), [])
        if len(gt) == 0 and len(dt) == 0:
            return None
        for g in gt:
            g['_ignore'] = 1 if (g['ignore'] or g['area'] < a_rng[0] or g['area'] > a_rng[1]) else 0
        gtind = sorted(range(len(gt)), key=lambda i: gt[i]['_ignore'])
        gt = [gt[i] for i in gtind]
        dtind = sorted(range(len(dt)), key=lambda i: -dt[i]['score'])
        dt = [dt[i] for i in dtind[0:max_det]]
        iscrowd = [int(o['iscrowd']) for o in gt]
        if len(ious) > 0:
            ious = [[row[j] for j in gtind] for row in ious]
        T, G, D = len(self.iou_thrs), len(gt), len(dt)
        gtm = [[0] * G for _ in range(T)]
        dtm = [[0] * D for _ in range(T)]
        gt_ig = [g['_ignore'] for g in gt]
        dt_ig = [[0] * D for _ in range(T)]
        if len(ious) != 0:
            for tind, t in enumerate(self.iou_thrs):
                for dind, d in enumerate(dt):
                    iou = min([t, 1 - 1e-10])
                    m = -1
                    for gind, g in enumerate(gt):
                        if gtm[tind][gind] > 0 and not iscrowd[gind]:
                            continue
                        if m > -1 and gt_ig[m] == 0 and gt_ig[gind] == 1:
                            break
                        if ious[dind][gind] < iou:
                            continue
                        iou = ious[dind][gind]
                        m = gind
                    if m == -1:
                        continue
                    dt_ig[tind][dind] = gt_ig[m]
                    dtm[tind][dind] = gt[m]['id']
                    gtm[tind][m] = d['id']
        for tind in range(T):
            for dind, d in enumerate(dt):
                out = d['area'] < a_rng[0] or d['area'] > a_rng[1]
                dt_ig[tind][dind] = bool(dt_ig[tind][dind]) or (dtm[tind][dind] == 0 and out)
        return {'dtMatches': dtm, 'dtScores': [d['score'] for d in dt], 'gtIgnore': gt_ig, 'dtIgnore': dt_ig}

    def evaluate(self):
        ious = {(i, c): self.compute_iou(i, c) for i in self.img_ids for c in self.cat_ids}
        self.eval_imgs = [self.evaluate_img(i, c, a, self.max_dets[-1], ious[i, c])
                          for c in self.cat_ids for a in self.area_rng for i in self.img_ids]

    def accumulate(self):
        T, R, K, A, M = len(self.iou_thrs), len(self.rec_thrs), len(self.cat_ids), len(self.area_rng), len(self.max_dets)
        self.precision = {}
        self.recall = {}
        I0 = len(self.img_ids)
        for k in range(K):
            for a in range(A):
                for m, max_det in enumerate(self.max_dets):
                    E = [self.eval_imgs[k * A * I0 + a * I0 + i] for i in range(I0)]
                    E = [e for e in E if e is not None]
                    if len(E) == 0:
                        continue
                    dt_scores = [s for e in E for s in e['dtScores'][0:max_det]]
                    inds = sorted(range(len(dt_scores)), key=lambda i: -dt_scores[i])
                    dt_scores_sorted = [dt_scores[i] for i in inds]
                    gt_ig = [g for e in E for g in e['gtIgnore']]
                    npig = sum(1 for g in gt_ig if g == 0)
                    if npig == 0:
                        continue
                    for t in range(T):
                        dtm = [v for e in E for v in e['dtMatches'][t][0:max_det]]
                        dtig = [v for e in E for v in e['dtIgnore'][t][0:max_det]]
                        dtm = [dtm[i] for i in inds]
                        dtig = [dtig[i] for i in inds]
                        tp_sum, fp_sum, tp, fp = [], [], 0, 0
                        for mt, ig in zip(dtm, dtig):
                            tp += 1 if (mt and not ig) else 0
                            fp += 1 if (not mt and not ig) else 0
                            tp_sum.append(float(tp))
                            fp_sum.append(float(fp))
                        nd = len(tp_sum)
                        rc = [x / npig for x in tp_sum]
                        pr = [x / (y + x + EPS) for x, y in zip(tp_sum, fp_sum)]
                        q = [0.0] * R
                        self.recall[t, k, a, m] = rc[-1] if nd else 0
                        for i in range(nd - 1, 0, -1):
                            if pr[i] > pr[i - 1]:
                                pr[i - 1] = pr[i]
                        for ri, thr in enumerate(self.rec_thrs):
                            pi = bisect.bisect_left(rc, thr)
                            if pi >= nd:
                                break
                            q[ri] = pr[pi]
                        for r in range(R):
                            self.precision[t, r, k, a, m] = q[r]

    def summarize_one(self, ap, iou_thr=None, area='all', max_dets=100):
        T, R, K = len(self.iou_thrs), len(self.rec_thrs), len(self.cat_ids)
        ts = [t for t in range(T) if iou_thr is None or self.iou_thrs[t] == iou_thr]
        aind = [i for i, l in enumerate(self.area_lbl) if l == area]
        mind = [i for i, v in enumerate(self.max_dets) if v == max_dets]
        s = []
        for t in ts:
            for r in (range(R) if ap else [None]):
                for k in range(K):
                    for a in aind:
                        for m in mind:
                            v = self.precision.get((t, r, k, a, m), -1) if ap else self.recall.get((t, k, a, m), -1)
                            if v > -1:
                                s.append(v)
        return -1 if not s else pairwise_sum(s) / len(s)

    def summarize(self):
        md = self.max_dets
        return [self.summarize_one(1), self.summarize_one(1, .5, max_dets=md[2]),
                self.summarize_one(1, .75, max_dets=md[2]), self.summarize_one(1, area='small', max_dets=md[2]),
                self.summarize_one(1, area='medium', max_dets=md[2]),
                self.summarize_one(1, area='large', max_dets=md[2]), self.summarize_one(0, max_dets=md[0]),
                self.summarize_one(0, max_dets=md[1]), self.summarize_one(0, max_dets=md[2]),
                self.summarize_one(0, area='small', max_dets=md[2]),
                self.summarize_one(0, area='medium', max_dets=md[2]),
                self.summarize_one(0, area='large', max_dets=md[2])]


def make_data(seed):
    rng = random.Random(seed)
    gt = {'images': [], 'annotations': [], 'categories': [{'id': 1, 'name': 'apple'}, {'id': 3, 'name': 'pear'}]}
    dts = []
    ann_id = 1
    image_ids = rng.sample(range(1, 500), 60)
    for image_id in image_ids:
        gt['images'].append({'id': image_id})
        n = rng.choice([0, 1, 5, 20, 40])
        for _ in range(n):
            side = rng.choice([8, 20, 32, 40, 96, 120]) if rng.random() < 0.3 else 4 + 150 * rng.random() ** 2
            w = round(side * (0.7 + 0.6 * rng.random()), rng.choice([0, 1, 2]))
            h = round(side * (0.7 + 0.6 * rng.random()), rng.choice([0, 1, 2]))
            x, y = round(600 * rng.random(), 1), round(400 * rng.random(), 1)
            area = rng.choice([w * h, round(w * h * 0.7, 2), 1024, 9216])
            cat = rng.choice([1, 3])
            crowd = 1 if rng.random() < 0.05 else 0
            gt['annotations'].append({'id': ann_id, 'image_id': image_id, 'category_id': cat, 'bbox': [x, y, w, h],
                                      'area': area, 'iscrowd': crowd})
            ann_id += 1
            for _ in range(rng.choice([0, 1, 1, 2, 3])):
                j = lambda s: s * (rng.random() - 0.5) * 0.4
                dts.append({'image_id': image_id, 'category_id': cat if rng.random() < 0.9 else rng.choice([1, 2, 3]),
                            'bbox': [x + j(w), y + j(h), max(0.5, w + j(w)), max(0.5, h + j(h))],
                            'score': round(rng.random(), rng.choice([1, 2, 6]))})
        if rng.random() < 0.8:
            for _ in range(rng.randint(0, 30)):
                dts.append({'image_id': image_id, 'category_id': rng.choice([1, 3]),
                            'bbox': [600 * rng.random(), 400 * rng.random(), 2 + 80 * rng.random(), 2 + 80 * rng.random()],
                            'score': round(rng.random() * 0.7, 2)})
    return gt, dts


def main():
    ffdtb, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    failures = 0
    # Optional GT and DT paths: compare on those files instead of the generated ones.
    given = sys.argv[3:5] if len(sys.argv) >= 5 else None
    for seed in ((0,) if given else (1, 2, 3)):
        if given:
            gt, dts = (json.load(open(p)) for p in given)
        else:
            gt, dts = make_data(seed)
        with open(os.path.join(work, 'gt.json'), 'w') as f:
            json.dump(gt, f)
        with open(os.path.join(work, 'dt.json'), 'w') as f:
            json.dump(dts, f)
        for max_dets in ([1, 10, 100], [1, 10, 20]):
            ref = CocoEval(gt, dts, max_dets)
            ref.evaluate()
            ref.accumulate()
            expected = ref.summarize()
            out = os.path.join(work, 'results.json')
            subprocess.run([ffdtb, 'eval-detections', '--gt', os.path.join(work, 'gt.json'), '--dt',
                            os.path.join(work, 'dt.json'), '--sizes', 'coco', '--max-dets', str(max_dets[2]),
                            '--pycocotools-headline', '--pycocotools-ignore', '--out', out],
                           check=True, stdout=subprocess.DEVNULL)
            with open(out) as f:
                got = json.load(f)['stats']
            for i, (e, g) in enumerate(zip(expected, got)):
                if e != g:
                    failures += 1
                    print(f'seed {seed} maxDets {max_dets} stats[{i}]: reference {e!r}, ffdtb {g!r}')
            print(f'seed {seed} maxDets {max_dets}: ' + ' '.join(f'{v:.3f}' for v in expected))
    if failures:
        print(f'{failures} stats differ')
        sys.exit(1)
    print('all stats equal, bit for bit')


if __name__ == '__main__':
    main()
