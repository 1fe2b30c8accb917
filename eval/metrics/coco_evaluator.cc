#include "eval/metrics/coco_evaluator.h"

#include <algorithm>
#include <cfloat>
#include <numeric>
#include <stdexcept>
#include <string>

namespace ffd::eval {
namespace {

constexpr uint32_t kIgnoreShift = 16;  // marks: TP bits 0..15, ignore bits 16..31

// bbIou of pycocotools' maskApi.c for one pair; `crowd` divides by the detection area.
double BoxIou(const Box& dt, double dt_area, const Box& gt, double gt_area, bool crowd) {
  const double w = std::min(dt.x1, gt.x1) - std::max(dt.x0, gt.x0);
  if (w <= 0) return 0;
  const double h = std::min(dt.y1, gt.y1) - std::max(dt.y0, gt.y0);
  if (h <= 0) return 0;
  const double inter = w * h;
  const double uni = crowd ? dt_area : dt_area + gt_area - inter;
  return inter / uni;
}

bool GtIgnoredInBucket(const GroundTruthBox& gt, bool ignored, const Bucket& bucket) {
  if (ignored) return true;
  switch (bucket.attribute) {
    case BucketAttribute::kArea:
      return !bucket.Contains(gt.BucketArea());
    case BucketAttribute::kVisibleFraction:
      return !gt.visible_fraction || !bucket.Contains(*gt.visible_fraction);
    case BucketAttribute::kDistance:
      return !gt.distance_m || !bucket.Contains(*gt.distance_m);
  }
  return true;
}

}  // namespace

int EvalResult::BucketIndex(const std::string& name) const {
  for (int a = 0; a < A(); ++a) {
    if (buckets[a].name == name) return a;
  }
  return -1;
}

Evaluator::Evaluator(EvalParams params) : params_(std::move(params)) {
  params_.Validate();
  buckets_ = params_.AllBuckets();
  wanted_categories_ = params_.category_ids;
  std::sort(wanted_categories_.begin(), wanted_categories_.end());
  wanted_categories_.erase(std::unique(wanted_categories_.begin(), wanted_categories_.end()),
                           wanted_categories_.end());
}

void Evaluator::AddFrame(int64_t image_id, const std::vector<GroundTruthBox>& gt,
                         const std::vector<Detection>& detections) {
  const std::string image = "image " + std::to_string(image_id);
  for (size_t i = 0; i < gt.size(); ++i) {
    const std::string where = image + ", ground truth " + std::to_string(i);
    if (gt[i].image_id != image_id) {
      throw std::invalid_argument(where + ": image_id is " + std::to_string(gt[i].image_id) +
                                  ", expected " + std::to_string(image_id));
    }
    ValidateGroundTruth(gt[i], where);
  }
  for (size_t i = 0; i < detections.size(); ++i) {
    const std::string where = image + ", detection " + std::to_string(i);
    if (detections[i].image_id != image_id) {
      throw std::invalid_argument(where + ": image_id is " +
                                  std::to_string(detections[i].image_id) + ", expected " +
                                  std::to_string(image_id));
    }
    ValidateDetection(detections[i], where);
  }
  if (image_ids_.count(image_id)) throw std::invalid_argument(image + " was already added");
  image_ids_.insert(image_id);

  // Group by category, keeping input order within each.
  std::vector<int64_t> categories;
  for (const auto& g : gt) categories.push_back(g.category_id);
  for (const auto& d : detections) categories.push_back(d.category_id);
  std::sort(categories.begin(), categories.end());
  categories.erase(std::unique(categories.begin(), categories.end()), categories.end());
  std::vector<const GroundTruthBox*> gt_of_category;
  std::vector<const Detection*> dt_of_category;
  for (const int64_t category : categories) {
    if (!wanted_categories_.empty() &&
        !std::binary_search(wanted_categories_.begin(), wanted_categories_.end(), category)) {
      continue;
    }
    gt_of_category.clear();
    dt_of_category.clear();
    for (const auto& g : gt) {
      if (g.category_id == category) gt_of_category.push_back(&g);
    }
    for (const auto& d : detections) {
      if (d.category_id == category) dt_of_category.push_back(&d);
    }
    AddImageCategory(image_id, category, gt_of_category, dt_of_category);
  }
}

void Evaluator::AddImageCategory(int64_t image_id, int64_t category_id,
                                 const std::vector<const GroundTruthBox*>& gt,
                                 const std::vector<const Detection*>& detections) {
  const int num_buckets = static_cast<int>(buckets_.size());
  const int num_thresholds = static_cast<int>(params_.iou_thresholds.size());
  CategoryState& state = categories_[category_id];
  if (state.num_gt.empty()) state.num_gt.assign(num_buckets, 0);

  // Detections by score, highest first, ties in input order; cut to the largest max_dets.
  std::vector<uint32_t> order(detections.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) {
    return detections[a]->score > detections[b]->score;
  });
  const size_t nd = std::min(order.size(), static_cast<size_t>(params_.max_dets.back()));
  order.resize(nd);
  const size_t ng = gt.size();

  std::vector<uint8_t> crowd(ng), ignored(ng);
  std::vector<double> gt_area(ng);
  for (size_t g = 0; g < ng; ++g) {
    crowd[g] = gt[g]->iscrowd;
    ignored[g] = gt[g]->iscrowd || (params_.honour_ignore_flag && gt[g]->ignore);
    gt_area[g] = gt[g]->bbox.Area();
  }

  // Candidate ground truth per detection: IoU reaching the lowest threshold (COCOeval's loop
  // skips every other pair at every threshold), in ground-truth input order.
  const double lowest = std::min(params_.iou_thresholds.front(), 1 - 1e-10);
  std::vector<uint32_t> cand_begin(nd + 1, 0);
  std::vector<uint32_t> cand_gt;
  std::vector<double> cand_iou;
  std::vector<double> dt_area(nd);
  for (size_t d = 0; d < nd; ++d) {
    const Detection& det = *detections[order[d]];
    dt_area[d] = det.bbox.Area();
    for (size_t g = 0; g < ng; ++g) {
      const double iou = BoxIou(det.bbox, dt_area[d], gt[g]->bbox, gt_area[g], crowd[g]);
      if (iou >= lowest) {
        cand_gt.push_back(static_cast<uint32_t>(g));
        cand_iou.push_back(iou);
      }
    }
    cand_begin[d + 1] = static_cast<uint32_t>(cand_gt.size());
  }

  const size_t begin = state.scores.size();
  for (size_t d = 0; d < nd; ++d) state.scores.push_back(detections[order[d]]->score);
  state.marks.resize(state.marks.size() + nd * num_buckets, 0);
  state.segments.push_back({image_id, static_cast<uint32_t>(begin), static_cast<uint32_t>(nd)});

  std::vector<uint8_t> gt_ignored(ng);
  const uint32_t all_thresholds = (1u << num_thresholds) - 1;
  std::vector<uint16_t> gt_taken(ng);  // bit t: taken at threshold t
  for (int a = 0; a < num_buckets; ++a) {
    const Bucket& bucket = buckets_[a];
    for (size_t g = 0; g < ng; ++g) {
      gt_ignored[g] = GtIgnoredInBucket(*gt[g], ignored[g], bucket);
      if (!gt_ignored[g]) ++state.num_gt[a];
    }
    std::fill(gt_taken.begin(), gt_taken.end(), 0);
    for (size_t d = 0; d < nd; ++d) {
      const bool outside =
          bucket.attribute == BucketAttribute::kArea && !bucket.Contains(dt_area[d]);
      if (cand_begin[d] == cand_begin[d + 1]) {  // overlaps nothing: FP or, outside, ignored
        state.marks[(begin + d) * num_buckets + a] = outside ? all_thresholds << kIgnoreShift : 0;
        continue;
      }
      uint32_t mark = 0;
      for (int t = 0; t < num_thresholds; ++t) {
        const uint16_t bit = static_cast<uint16_t>(1u << t);
        double best = std::min(params_.iou_thresholds[t], 1 - 1e-10);
        int match = -1;
        // Counted ground truth first (COCOeval sorts ignored last and stops at the first ignored
        // one once a counted one matched), then ignored ground truth.
        for (int pass = 0; pass < 2 && match < 0; ++pass) {
          for (uint32_t c = cand_begin[d]; c < cand_begin[d + 1]; ++c) {
            const uint32_t g = cand_gt[c];
            if (gt_ignored[g] != pass) continue;
            if ((gt_taken[g] & bit) && !crowd[g]) continue;
            if (cand_iou[c] < best) continue;
            best = cand_iou[c];
            match = static_cast<int>(g);
          }
        }
        if (match >= 0) {
          gt_taken[match] |= bit;
          mark |= gt_ignored[match] ? (uint32_t{bit} << kIgnoreShift) : uint32_t{bit};
        } else if (outside) {
          mark |= uint32_t{bit} << kIgnoreShift;
        }
      }
      state.marks[(begin + d) * num_buckets + a] = mark;
    }
  }
}

EvalResult Evaluator::Evaluate() const {
  EvalResult result;
  result.params = params_;
  result.buckets = buckets_;
  result.num_images = num_images();
  if (!wanted_categories_.empty()) {
    result.category_ids = wanted_categories_;
  } else {
    for (const auto& [id, state] : categories_) result.category_ids.push_back(id);
  }
  const int T = result.T(), R = result.R(), K = result.K(), A = result.A(), M = result.M();
  result.precision.assign(static_cast<size_t>(T) * R * K * A * M, -1.0);
  result.recall.assign(static_cast<size_t>(T) * K * A * M, -1.0);
  result.num_gt.assign(static_cast<size_t>(K) * A, 0);
  result.num_dt.assign(K, 0);

  struct Entry {
    double score;
    uint32_t position;  // in the image-id-ordered concatenation: the tie-breaker
    uint32_t detection;
    uint32_t rank;  // within its image
  };
  std::vector<Entry> entries;
  std::vector<uint32_t> kept;   // entries of one max_dets, in score order
  std::vector<uint32_t> marks;  // their marks in one bucket
  std::vector<double> rc, pr;
  for (int k = 0; k < K; ++k) {
    const auto it = categories_.find(result.category_ids[k]);
    if (it == categories_.end()) continue;
    const CategoryState& state = it->second;
    for (int a = 0; a < A; ++a) result.num_gt[static_cast<size_t>(k) * A + a] = state.num_gt[a];
    result.num_dt[k] = static_cast<int64_t>(state.scores.size());

    std::vector<Segment> segments = state.segments;
    std::sort(segments.begin(), segments.end(),
              [](const Segment& x, const Segment& y) { return x.image_id < y.image_id; });
    entries.clear();
    for (const Segment& s : segments) {
      for (uint32_t i = 0; i < s.count; ++i) {
        entries.push_back(
            {state.scores[s.begin + i], static_cast<uint32_t>(entries.size()), s.begin + i, i});
      }
    }
    // np.argsort(-scores, kind='mergesort') of the concatenation: positions are unique, so an
    // unstable sort on (score desc, position) gives the same order.
    std::sort(entries.begin(), entries.end(), [](const Entry& x, const Entry& y) {
      return x.score > y.score || (x.score == y.score && x.position < y.position);
    });

    for (int m = 0; m < M; ++m) {
      // The max_dets cut of each image is a subsequence of the full concatenation, so its stable
      // sort is the full sorted order restricted to it.
      const uint32_t max_det = static_cast<uint32_t>(params_.max_dets[m]);
      kept.clear();
      for (const Entry& e : entries) {
        if (e.rank < max_det) kept.push_back(e.detection);
      }
      const size_t nd = kept.size();
      // Marks of the kept detections in score order, [i, A] (one gather, then strided scans).
      marks.resize(nd * A);
      for (size_t i = 0; i < nd; ++i) {
        std::copy_n(&state.marks[static_cast<size_t>(kept[i]) * A], A, &marks[i * A]);
      }
      for (int a = 0; a < A; ++a) {
        const int64_t npig = state.num_gt[a];
        if (npig == 0) continue;  // absent: stays -1
        for (int t = 0; t < T; ++t) {
          const uint32_t tp_bit = 1u << t, ig_bit = tp_bit << kIgnoreShift;
          // COCOeval computes rc = tp/npig and pr = tp/(tp+fp+eps) at every detection, makes pr
          // monotone from the right and reads it at searchsorted(rc, r, 'left'). Recall only
          // rises and precision only falls between true positives, so the first index with
          // rc >= r (r > 0) is a true positive and the suffix maximum is attained at a true
          // positive (or is pr[0] = 0 when the first detection is not one): evaluating the same
          // expressions at true positives alone gives the same numbers.
          double tp = 0, fp = 0;
          rc.clear();
          pr.clear();
          for (size_t i = 0; i < nd; ++i) {
            const uint32_t mark = marks[i * A + a];
            if (mark & ig_bit) continue;
            if (mark & tp_bit) {
              tp += 1;
              rc.push_back(tp / static_cast<double>(npig));
              pr.push_back(tp / (fp + tp + DBL_EPSILON));  // np.spacing(1)
            } else {
              fp += 1;
            }
          }
          result.recall[((static_cast<size_t>(t) * K + k) * A + a) * M + m] =
              tp / static_cast<double>(npig);
          const size_t n = rc.size();
          for (size_t i = n; i-- > 1;) {
            if (pr[i] > pr[i - 1]) pr[i - 1] = pr[i];
          }
          size_t index = 0;
          for (int r = 0; r < R; ++r) {
            // np.searchsorted(rc, thr, side='left'); past the end, COCOeval leaves 0.
            index = std::lower_bound(rc.begin() + index, rc.end(), params_.recall_thresholds[r]) -
                    rc.begin();
            const double q = index < n ? pr[index] : 0.0;
            result.precision[(((static_cast<size_t>(t) * R + r) * K + k) * A + a) * M + m] = q;
          }
        }
      }
    }
  }
  return result;
}

}  // namespace ffd::eval
