#include "detector/matcher.h"

#include <cmath>
#include <map>

#include "detector/assignment.h"

namespace ffd::detector {
namespace {

double SmoothL1(double x, double beta) {
  const double a = std::abs(x);
  return a < beta ? 0.5 * a * a / beta : a - 0.5 * beta;
}

bool Usable(const BoxF& b, const QueryLayout& layout) {
  return b.Width() > 1e-3f && b.Height() > 1e-3f && layout.TileAt(b.CenterX(), b.CenterY()) >= 0;
}

// CPU float copies of the predictions: p_fruit as -log p [B, Nq], boxes [B, Nq, 4].
struct CpuPredictions {
  torch::Tensor neg_log_fruit;
  torch::Tensor boxes;
};

CpuPredictions ToCpu(const ModelOutput& p, const QueryLayout& layout, size_t batch) {
  TORCH_CHECK(p.logits.dim() == 3 && p.logits.size(1) == layout.NumQueries() &&
                  p.logits.size(2) == kNumClasses && p.boxes.dim() == 3 &&
                  p.boxes.size(1) == layout.NumQueries() && p.boxes.size(2) == 4,
              "matcher: expected logits [B, ", layout.NumQueries(), ", 2] and boxes [B, ",
              layout.NumQueries(), ", 4], got ", p.logits.sizes(), " and ", p.boxes.sizes());
  TORCH_CHECK(static_cast<size_t>(p.logits.size(0)) == batch, "matcher: ", p.logits.size(0),
              " predictions but ", batch, " ground-truth lists");
  torch::NoGradGuard no_grad;
  CpuPredictions c;
  c.neg_log_fruit = (-torch::log_softmax(p.logits.detach().to(torch::kCPU, torch::kFloat32), 2)
                          .select(2, kFruitClass))
                        .contiguous();
  c.boxes = p.boxes.detach().to(torch::kCPU, torch::kFloat32).contiguous();
  return c;
}

double PairCost(float neg_log_fruit, const float* pred, const EncodedBox& target,
                const MatchCostConfig& cost) {
  double box = 0.0;
  for (int k = 0; k < 4; ++k) box += SmoothL1(pred[k] - target[k], cost.smooth_l1_beta);
  return neg_log_fruit + cost.box_weight * box;
}

}  // namespace

std::vector<ImageMatch> MatchTiled(const ModelOutput& predictions,
                                   const std::vector<std::vector<BoxF>>& ground_truth,
                                   const QueryLayout& layout, const MatchCostConfig& cost) {
  const CpuPredictions p = ToCpu(predictions, layout, ground_truth.size());
  auto nlf = p.neg_log_fruit.accessor<float, 2>();
  const float* boxes = p.boxes.data_ptr<float>();
  const int n_g = layout.queries_per_tile;
  std::vector<ImageMatch> result(ground_truth.size());
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    const std::vector<BoxF>& gt = ground_truth[i];
    std::map<int, std::vector<int>> by_tile;  // tile -> gt indices (only occupied tiles)
    for (size_t g = 0; g < gt.size(); ++g) {
      if (!Usable(gt[g], layout)) {
        ++result[i].unmatched_gt;
        continue;
      }
      by_tile[layout.TileAt(gt[g].CenterX(), gt[g].CenterY())].push_back(static_cast<int>(g));
    }
    for (const auto& [tile, members] : by_tile) {
      const int rows = static_cast<int>(members.size());
      std::vector<double> c(static_cast<size_t>(rows) * n_g);
      for (int r = 0; r < rows; ++r) {
        const EncodedBox target = EncodeBox(gt[members[r]], layout, tile);
        for (int s = 0; s < n_g; ++s) {
          const int q = layout.QueryIndex(tile, s);
          const float* pred = boxes + (static_cast<int64_t>(i) * layout.NumQueries() + q) * 4;
          c[static_cast<size_t>(r) * n_g + s] = PairCost(nlf[i][q], pred, target, cost);
        }
      }
      const std::vector<int> assigned = SolveAssignment(c, rows, n_g);
      for (int r = 0; r < rows; ++r) {
        if (assigned[r] < 0) {
          ++result[i].unmatched_gt;
          continue;
        }
        result[i].query.push_back(layout.QueryIndex(tile, assigned[r]));
        result[i].gt.push_back(members[r]);
      }
    }
  }
  return result;
}

std::vector<ImageMatch> MatchGlobal(const ModelOutput& predictions,
                                    const std::vector<std::vector<BoxF>>& ground_truth,
                                    const QueryLayout& layout, const MatchCostConfig& cost) {
  const CpuPredictions p = ToCpu(predictions, layout, ground_truth.size());
  auto nlf = p.neg_log_fruit.accessor<float, 2>();
  const float* boxes = p.boxes.data_ptr<float>();
  const int nq = layout.NumQueries();
  std::vector<ImageMatch> result(ground_truth.size());
  for (size_t i = 0; i < ground_truth.size(); ++i) {
    std::vector<int> members;
    for (size_t g = 0; g < ground_truth[i].size(); ++g) {
      if (Usable(ground_truth[i][g], layout)) {
        members.push_back(static_cast<int>(g));
      } else {
        ++result[i].unmatched_gt;
      }
    }
    const int rows = static_cast<int>(members.size());
    if (rows == 0) continue;
    std::vector<double> c(static_cast<size_t>(rows) * nq);
    for (int r = 0; r < rows; ++r) {
      const BoxF& b = ground_truth[i][members[r]];
      for (int tile = 0; tile < layout.NumTiles(); ++tile) {
        const EncodedBox target = EncodeBox(b, layout, tile);
        for (int s = 0; s < layout.queries_per_tile; ++s) {
          const int q = layout.QueryIndex(tile, s);
          const float* pred = boxes + (static_cast<int64_t>(i) * nq + q) * 4;
          c[static_cast<size_t>(r) * nq + q] = PairCost(nlf[i][q], pred, target, cost);
        }
      }
    }
    const std::vector<int> assigned = SolveAssignment(c, rows, nq);
    for (int r = 0; r < rows; ++r) {
      if (assigned[r] < 0) {
        ++result[i].unmatched_gt;
        continue;
      }
      result[i].query.push_back(assigned[r]);
      result[i].gt.push_back(members[r]);
    }
  }
  return result;
}

LossTerms ComputeLoss(const ModelOutput& predictions, const std::vector<ImageMatch>& matches,
                      const std::vector<std::vector<BoxF>>& ground_truth, const QueryLayout& layout,
                      const LossConfig& config) {
  const int64_t b = predictions.logits.size(0);
  const int64_t nq = layout.NumQueries();
  TORCH_CHECK(
      static_cast<int64_t>(matches.size()) == b && static_cast<int64_t>(ground_truth.size()) == b,
      "ComputeLoss: ", b, " predictions, ", matches.size(), " matches, ", ground_truth.size(),
      " ground-truth lists");
  torch::Tensor classes = torch::full({b, nq}, kBackgroundClass, torch::kInt64);  // [B, Nq]
  auto cls = classes.accessor<int64_t, 2>();
  std::vector<int64_t> flat_index;  // b * Nq + q of matched queries
  std::vector<float> targets;       // [M, 4] encoded ground truth
  LossTerms terms;
  for (int64_t i = 0; i < b; ++i) {
    terms.unmatched_gt += matches[i].unmatched_gt;
    for (size_t m = 0; m < matches[i].query.size(); ++m) {
      const int64_t q = matches[i].query[m];
      cls[i][q] = kFruitClass;
      flat_index.push_back(i * nq + q);
      const EncodedBox e = EncodeBox(ground_truth[i][matches[i].gt[m]], layout,
                                     layout.TileOfQuery(static_cast<int>(q)));
      targets.insert(targets.end(), e.begin(), e.end());
    }
  }
  terms.matched = static_cast<int64_t>(flat_index.size());
  const auto device = predictions.logits.device();
  const torch::Tensor weight =
      torch::tensor({static_cast<float>(config.background_weight), 1.0f}).to(device);
  terms.classification = torch::nn::functional::cross_entropy(
      predictions.logits.reshape({b * nq, kNumClasses}), classes.view({b * nq}).to(device),
      torch::nn::functional::CrossEntropyFuncOptions().weight(weight));
  if (terms.matched > 0) {
    const torch::Tensor index = torch::tensor(flat_index, torch::kInt64).to(device);
    const torch::Tensor pred = predictions.boxes.reshape({b * nq, 4}).index_select(0, index);
    const torch::Tensor target =
        torch::from_blob(targets.data(), {terms.matched, 4}, torch::kFloat32).clone().to(device);
    const torch::Tensor diff = (pred - target).abs();
    const double beta = config.smooth_l1_beta;
    const torch::Tensor l1 = torch::where(diff < beta, 0.5 * diff * diff / beta, diff - 0.5 * beta);
    terms.box = l1.sum() / static_cast<double>(terms.matched);
  } else {
    terms.box = predictions.boxes.sum() * 0.0;
  }
  terms.total = terms.classification + config.box_weight * terms.box;
  return terms;
}

}  // namespace ffd::detector
