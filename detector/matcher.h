// Query assignment and the training objective (paper, "Tiled Hungarian Matching" and "Objective
// Function"). The matching cost of a (ground truth, prediction) pair is the loss itself:
//   L_match = -log p_fruit + lambda * sum_k smoothL1_beta(b_hat_k - b_k)
// with b the ground truth encoded relative to the prediction's tile (box_codec.h), so comparing in
// the encoded space is the same as denormalising the prediction first.
#ifndef FFD_DETECTOR_MATCHER_H_
#define FFD_DETECTOR_MATCHER_H_

#include <cstdint>
#include <vector>

#include "detector/box_codec.h"
#include "detector/model.h"

namespace ffd::detector {

struct MatchCostConfig {
  double box_weight = 1.0;      // lambda
  double smooth_l1_beta = 1.0;  // beta
};

// One image's assignment: pairs (query[i], gt[i]).
struct ImageMatch {
  std::vector<int64_t> query;
  std::vector<int64_t> gt;
  // Ground truth left without a query: a tile held more than N_g boxes (the exact solver keeps the
  // N_g of them with the cheapest joint assignment), or the box was degenerate / outside the image.
  int unmatched_gt = 0;
};

// Tiled Hungarian matching: each ground-truth box belongs to the tile holding its centre and is
// matched (exact assignment) against that tile's N_g predictions only. Predictions may live on any
// device; they are copied to the CPU.
std::vector<ImageMatch> MatchTiled(const ModelOutput& predictions,
                                   const std::vector<std::vector<BoxF>>& ground_truth,
                                   const QueryLayout& layout, const MatchCostConfig& cost);

// DETR-style global Hungarian matching of every ground truth against all N_q queries (for the
// paper's timing comparison); a box matched to a query of another tile is encoded relative to that
// query's tile.
std::vector<ImageMatch> MatchGlobal(const ModelOutput& predictions,
                                    const std::vector<std::vector<BoxF>>& ground_truth,
                                    const QueryLayout& layout, const MatchCostConfig& cost);

struct LossConfig {
  double background_weight = 0.1;  // CE weight of the background class; fruit weighs 1
  double box_weight = 1.0;         // lambda
  double smooth_l1_beta = 1.0;
};

struct LossTerms {
  torch::Tensor total;           // scalar: classification + lambda * box
  torch::Tensor classification;  // scalar: class-weighted mean CE over all B * N_q queries
  torch::Tensor box;             // scalar: smooth L1 summed over 4 coords, mean over matched pairs
  int64_t matched = 0;
  int64_t unmatched_gt = 0;
};

// Unmatched queries learn background; matched ones learn fruit and their ground truth's box.
LossTerms ComputeLoss(const ModelOutput& predictions, const std::vector<ImageMatch>& matches,
                      const std::vector<std::vector<BoxF>>& ground_truth, const QueryLayout& layout,
                      const LossConfig& config);

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_MATCHER_H_
