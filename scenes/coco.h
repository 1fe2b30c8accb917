// COCO detection datasets: building the JSON from ground truth, run-length encoding of instance
// masks, and loading a file back (tests, dataset-stats). Boxes become COCO's x y w h only here, at
// the file boundary (ARCHITECTURE.md). Ids start at 1.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "scenes/label.h"

namespace ffd::scenes {

// COCO uncompressed RLE of a binary mask given by its set pixels (row-major indices v * width + u):
// run lengths over the mask in column-major order (COCO's Fortran order), starting with a run of
// zeros (possibly empty).
std::vector<int> EncodeRle(const std::vector<int>& pixels, int width, int height);
// Inverse of EncodeRle: row-major indices of the set pixels, sorted.
// Throws std::invalid_argument on a non-positive size, a negative count or counts past the image.
std::vector<int> DecodeRle(const std::vector<int>& counts, int width, int height);

struct CocoImageInfo {
  std::string file_name;       // relative to the dataset folder, e.g. images/000001.png
  std::string base_file_name;  // the same view without fruit (scene synthesis)
  std::string mask_file_name;  // 16-bit PNG: value k = the image's k-th annotation, 0 = none
  int width = 0, height = 0;
  std::string scene_type;
  std::uint64_t scene_seed = 0;
  int view = 0;           // index of the view within its scene
  nlohmann::json camera;  // pose and intrinsics
};

class CocoBuilder {
 public:
  CocoBuilder();
  // Adds an image and one annotation per fruit label with at least one visible pixel (fully hidden
  // fruit are counted in the image's "fully_occluded"); returns the image id. Annotation k of this
  // image (1-based, in order) is mask value k.
  int AddImage(const CocoImageInfo& image, const GroundTruth& gt);
  void SetInfo(const nlohmann::json& info) { json_["info"] = info; }
  const nlohmann::json& json() const { return json_; }
  int num_images() const { return next_image_id_ - 1; }
  int num_annotations() const { return next_annotation_id_ - 1; }
  // Writes the JSON to `path` through a temporary file and a rename.
  void Write(const std::string& path) const;

 private:
  nlohmann::json json_;
  int next_image_id_ = 1, next_annotation_id_ = 1;
};

// Reads a COCO JSON file; throws std::runtime_error naming the path on failure.
nlohmann::json LoadCocoJson(const std::string& path);

// Checks a COCO detection dataset for consistency: unique ids from 1, every annotation's image
// exists, bbox equals the extent of its RLE mask, area equals the mask's pixel count. Returns the
// problems found (empty = consistent).
std::vector<std::string> CheckCoco(const nlohmann::json& coco);

// Dataset statistics as in the paper's table: average instance size and instances per image, and
// a histogram of instance size sqrt(w * h) in px. Ignored annotations are left out.
struct DatasetStats {
  int images = 0, instances = 0, ignored = 0;
  double mean_width = 0, mean_height = 0;  // px
  double mean_size = 0;                    // px, mean sqrt(w * h)
  double instances_per_image = 0;
  double bin_width = 4;        // px
  std::vector<int> histogram;  // instances per size bin [k * bin_width, (k+1) * bin_width)
  std::string ToText() const;
};
DatasetStats ComputeStats(const nlohmann::json& coco, double bin_width = 4);

}  // namespace ffd::scenes
