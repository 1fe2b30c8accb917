#include "eval/metrics/coco_io.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <stdexcept>
#include <unordered_set>
#include <utility>

namespace ffd::eval {
namespace {

using nlohmann::json;

const json& Field(const json& entry, const char* key, const std::string& where) {
  const auto it = entry.find(key);
  if (it == entry.end()) throw std::invalid_argument(where + ": missing \"" + key + "\"");
  return *it;
}

int64_t IntField(const json& entry, const char* key, const std::string& where) {
  const json& value = Field(entry, key, where);
  if (!value.is_number_integer()) {
    throw std::invalid_argument(where + ": \"" + key + "\" must be an integer, got " +
                                value.dump());
  }
  return value.get<int64_t>();
}

double NumberField(const json& value, const std::string& name, const std::string& where) {
  if (!value.is_number()) {
    throw std::invalid_argument(where + ": \"" + name + "\" must be a number, got " + value.dump());
  }
  return value.get<double>();
}

// COCO [x, y, w, h] -> x0 y0 x1 y1, rejecting what pycocotools would silently mis-evaluate.
Box BboxField(const json& entry, const std::string& where) {
  const json& value = Field(entry, "bbox", where);
  if (!value.is_array() || value.size() != 4 ||
      !std::all_of(value.begin(), value.end(), [](const json& v) { return v.is_number(); })) {
    throw std::invalid_argument(where + ": \"bbox\" must be [x, y, w, h] (4 numbers), got " +
                                value.dump());
  }
  const double x = value[0].get<double>(), y = value[1].get<double>();
  const double w = value[2].get<double>(), h = value[3].get<double>();
  if (!(w >= 0) || !(h >= 0)) {
    throw std::invalid_argument(where + ": \"bbox\" width and height must be >= 0, got " +
                                value.dump());
  }
  return Box::FromXywh(x, y, w, h);
}

bool FlagField(const json& entry, const char* key, const std::string& where) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return false;
  if (it->is_boolean()) return it->get<bool>();
  if (it->is_number_integer()) return it->get<int64_t>() != 0;
  throw std::invalid_argument(where + ": \"" + key + "\" must be 0/1 or a boolean, got " +
                              it->dump());
}

std::optional<double> OptionalNumber(const json& entry, const char* key, const std::string& where) {
  const auto it = entry.find(key);
  if (it == entry.end() || it->is_null()) return std::nullopt;
  return NumberField(*it, key, where);
}

const json& ArrayField(const json& root, const char* key, const std::string& source) {
  if (!root.is_object())
    throw std::invalid_argument(source + ": COCO ground truth must be a JSON object");
  const json& value = Field(root, key, source);
  if (!value.is_array()) throw std::invalid_argument(source + ": \"" + key + "\" must be an array");
  return value;
}

json BucketJson(const Bucket& b) {
  return {{"name", b.name},
          {"attribute", AttributeName(b.attribute)},
          {"lo", b.lo},
          {"hi", b.hi},
          {"lo_closed", b.lo_closed},
          {"hi_closed", b.hi_closed}};
}

}  // namespace

namespace {

// Both readers parse with a callback that converts each annotation / detection as soon as its
// object is complete and drops it from the DOM, so a results list of millions of detections never
// exists as a JSON tree.
template <typename Input>
json ParseWithCallback(Input&& input, const std::string& source,
                       const json::parser_callback_t& callback) {
  try {
    return json::parse(std::forward<Input>(input), callback);
  } catch (const json::parse_error& e) {
    throw std::runtime_error(source + ": malformed JSON at byte " + std::to_string(e.byte) + ": " +
                             e.what());
  }
}

GroundTruthBox AnnotationFromJson(const json& a, const std::string& where) {
  if (!a.is_object()) throw std::invalid_argument(where + ": must be an object, got " + a.dump());
  GroundTruthBox box;
  box.id = IntField(a, "id", where);
  box.image_id = IntField(a, "image_id", where);
  box.category_id = IntField(a, "category_id", where);
  box.bbox = BboxField(a, where);
  box.area = OptionalNumber(a, "area", where);
  box.iscrowd = FlagField(a, "iscrowd", where);
  box.ignore = FlagField(a, "ignore", where);
  box.visible_fraction = OptionalNumber(a, "visible_fraction", where);
  box.distance_m = OptionalNumber(a, "distance_m", where);
  ValidateGroundTruth(box, where);
  return box;
}

template <typename Input>
CocoGroundTruth ParseGroundTruth(Input&& input, const std::string& source) {
  CocoGroundTruth gt;
  gt.source = source;
  std::string section;  // the top-level key being parsed
  auto where = [&] {
    return source + ": annotations[" + std::to_string(gt.annotations.size()) + "]";
  };
  const json root = ParseWithCallback(
      std::forward<Input>(input), source, [&](int depth, json::parse_event_t event, json& parsed) {
        if (depth == 0 && event == json::parse_event_t::array_start) {
          throw std::invalid_argument(source + ": COCO ground truth must be a JSON object");
        }
        if (depth == 1 && event == json::parse_event_t::key) section = parsed.get<std::string>();
        if (depth != 2 || section != "annotations") return true;
        if (event == json::parse_event_t::object_end) {
          gt.annotations.push_back(AnnotationFromJson(parsed, where()));
          return false;
        }
        if (event == json::parse_event_t::value || event == json::parse_event_t::array_end) {
          throw std::invalid_argument(where() + ": must be an object, got " + parsed.dump());
        }
        return true;
      });
  const json& images = ArrayField(root, "images", source);
  std::vector<std::pair<int64_t, std::string>> id_files;
  for (size_t i = 0; i < images.size(); ++i) {
    const std::string at = source + ": images[" + std::to_string(i) + "]";
    std::string file_name;
    if (const auto it = images[i].find("file_name"); it != images[i].end()) {
      if (!it->is_string()) throw std::invalid_argument(at + ": \"file_name\" must be a string");
      file_name = it->get<std::string>();
    }
    id_files.emplace_back(IntField(images[i], "id", at), std::move(file_name));
  }
  std::sort(id_files.begin(), id_files.end());
  for (auto& [id, file_name] : id_files) {
    if (!gt.image_ids.empty() && gt.image_ids.back() == id) {
      throw std::invalid_argument(source + ": image id " + std::to_string(id) + " appears twice");
    }
    gt.image_ids.push_back(id);
    gt.file_names.push_back(std::move(file_name));
  }
  const json& categories = ArrayField(root, "categories", source);
  for (size_t i = 0; i < categories.size(); ++i) {
    const std::string at = source + ": categories[" + std::to_string(i) + "]";
    CocoCategory category{IntField(categories[i], "id", at), ""};
    if (const auto it = categories[i].find("name"); it != categories[i].end() && it->is_string()) {
      category.name = it->get<std::string>();
    }
    gt.categories.push_back(category);
  }
  std::sort(gt.categories.begin(), gt.categories.end(),
            [](const auto& x, const auto& y) { return x.id < y.id; });
  for (size_t i = 1; i < gt.categories.size(); ++i) {
    if (gt.categories[i].id == gt.categories[i - 1].id) {
      throw std::invalid_argument(source + ": category id " + std::to_string(gt.categories[i].id) +
                                  " appears twice");
    }
  }
  ArrayField(root, "annotations", source);  // present and an array (its entries were taken out)
  for (size_t i = 0; i < gt.annotations.size(); ++i) {
    const GroundTruthBox& box = gt.annotations[i];
    const std::string at = source + ": annotations[" + std::to_string(i) + "]";
    if (!std::binary_search(gt.image_ids.begin(), gt.image_ids.end(), box.image_id)) {
      throw std::invalid_argument(at + ": image_id " + std::to_string(box.image_id) +
                                  " is not in \"images\"");
    }
    if (!std::binary_search(gt.categories.begin(), gt.categories.end(),
                            CocoCategory{box.category_id, ""},
                            [](const auto& x, const auto& y) { return x.id < y.id; })) {
      throw std::invalid_argument(at + ": category_id " + std::to_string(box.category_id) +
                                  " is not in \"categories\"");
    }
  }
  return gt;
}

template <typename Input>
std::vector<Detection> ParseDetections(Input&& input, const std::string& source,
                                       const CocoGroundTruth& gt, int64_t* num_unknown_category) {
  std::vector<Detection> detections;
  int64_t unknown_category = 0;
  size_t index = 0;
  auto add = [&](const json& d) {
    const std::string where = source + ": [" + std::to_string(index++) + "]";
    if (!d.is_object()) throw std::invalid_argument(where + ": must be an object, got " + d.dump());
    Detection det;
    det.image_id = IntField(d, "image_id", where);
    det.category_id = IntField(d, "category_id", where);
    det.bbox = BboxField(d, where);
    det.score = NumberField(Field(d, "score", where), "score", where);
    ValidateDetection(det, where);
    if (!std::binary_search(gt.image_ids.begin(), gt.image_ids.end(), det.image_id)) {
      throw std::invalid_argument(where + ": image_id " + std::to_string(det.image_id) +
                                  " is not in the ground truth " + gt.source);
    }
    if (!std::binary_search(gt.categories.begin(), gt.categories.end(),
                            CocoCategory{det.category_id, ""},
                            [](const auto& x, const auto& y) { return x.id < y.id; })) {
      ++unknown_category;
      return;
    }
    detections.push_back(det);
  };
  const json root = ParseWithCallback(
      std::forward<Input>(input), source, [&](int depth, json::parse_event_t event, json& parsed) {
        if (depth == 0 &&
            (event == json::parse_event_t::object_start || event == json::parse_event_t::value)) {
          throw std::invalid_argument(
              source + ": detections must be a JSON array of {image_id, category_id, bbox, score}");
        }
        if (depth != 1) return true;
        if (event == json::parse_event_t::object_end || event == json::parse_event_t::value ||
            event == json::parse_event_t::array_end) {
          add(parsed);
          return false;
        }
        return true;
      });
  if (num_unknown_category) *num_unknown_category = unknown_category;
  return detections;
}

std::ifstream OpenForReading(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open for reading");
  return in;
}

}  // namespace

CocoGroundTruth ParseCocoGroundTruth(const std::string& text, const std::string& source) {
  return ParseGroundTruth(text, source);
}

CocoGroundTruth ReadCocoGroundTruth(const std::string& path) {
  std::ifstream in = OpenForReading(path);
  return ParseGroundTruth(in, path);
}

std::vector<Detection> ParseCocoDetections(const std::string& text, const std::string& source,
                                           const CocoGroundTruth& gt,
                                           int64_t* num_unknown_category) {
  return ParseDetections(text, source, gt, num_unknown_category);
}

std::vector<Detection> ReadCocoDetections(const std::string& path, const CocoGroundTruth& gt,
                                          int64_t* num_unknown_category) {
  std::ifstream in = OpenForReading(path);
  return ParseDetections(in, path, gt, num_unknown_category);
}

EvalResult EvaluateCoco(const CocoGroundTruth& gt, const std::vector<Detection>& detections,
                        EvalParams params) {
  if (params.category_ids.empty()) {
    for (const auto& c : gt.categories) params.category_ids.push_back(c.id);
  }
  Evaluator evaluator(std::move(params));
  // Bucket boxes by image (image ids are sorted, so positions come from binary search).
  const size_t n = gt.image_ids.size();
  auto position = [&](int64_t image_id) {
    return static_cast<size_t>(
        std::lower_bound(gt.image_ids.begin(), gt.image_ids.end(), image_id) -
        gt.image_ids.begin());
  };
  std::vector<std::vector<GroundTruthBox>> gt_by_image(n);
  std::vector<std::vector<Detection>> dt_by_image(n);
  for (const auto& a : gt.annotations) gt_by_image[position(a.image_id)].push_back(a);
  for (const auto& d : detections) {
    const size_t p = position(d.image_id);
    if (p == n || gt.image_ids[p] != d.image_id) {
      throw std::invalid_argument("detection for image_id " + std::to_string(d.image_id) +
                                  " which is not in the ground truth " + gt.source);
    }
    dt_by_image[p].push_back(d);
  }
  for (size_t i = 0; i < n; ++i) {
    evaluator.AddFrame(gt.image_ids[i], gt_by_image[i], dt_by_image[i]);
    std::vector<GroundTruthBox>().swap(gt_by_image[i]);
    std::vector<Detection>().swap(dt_by_image[i]);
  }
  return evaluator.Evaluate();
}

nlohmann::json ResultToJson(const EvalResult& result, const std::vector<SummaryLine>& summary,
                            const std::vector<CocoCategory>& categories) {
  json out;
  out["format"] = "ffdtb-detection-metrics/1";
  json stats = json::array(), lines = json::array(), named = json::object();
  for (const auto& line : summary) {
    stats.push_back(line.value);
    named[line.key] = line.value;
    lines.push_back(FormatSummaryLine(result, line));
  }
  out["stats"] = stats;  // COCOeval.stats order
  out["summary"] = named;
  out["summary_text"] = lines;

  const int all = result.BucketIndex("all");
  const int m_last = result.M() - 1;
  json per_category = json::array();
  for (int k = 0; k < result.K(); ++k) {
    json entry = {{"category_id", result.category_ids[k]}};
    for (const auto& c : categories) {
      if (c.id == result.category_ids[k]) entry["name"] = c.name;
    }
    entry["ap"] = all >= 0 ? CategoryAp(result, k, all, m_last) : -1.0;
    entry["num_gt"] = all >= 0 ? result.NumGt(k, all) : 0;
    entry["num_detections"] = result.num_dt[k];
    per_category.push_back(entry);
  }
  out["per_category"] = per_category;

  for (const auto attribute :
       {BucketAttribute::kArea, BucketAttribute::kVisibleFraction, BucketAttribute::kDistance}) {
    json bins = json::array();
    for (const auto& bin : Breakdown(result, attribute)) {
      bins.push_back({{"name", bin.name},
                      {"interval", bin.interval},
                      {"num_gt", bin.num_gt},
                      {"ap", bin.ap},
                      {"ap50", bin.ap50},
                      {"ar", bin.ar}});
    }
    out["breakdowns"][AttributeName(attribute)] = bins;
  }

  const EvalParams& p = result.params;
  json buckets = json::array();
  for (const auto& b : result.buckets) buckets.push_back(BucketJson(b));
  out["params"] = {{"iou_thresholds", p.iou_thresholds},
                   {"num_recall_thresholds", p.recall_thresholds.size()},
                   {"max_dets", p.max_dets},
                   {"buckets", buckets},
                   {"headline_max_dets_100", p.headline_max_dets_100},
                   {"honour_ignore_flag", p.honour_ignore_flag}};
  out["num_images"] = result.num_images;
  return out;
}

}  // namespace ffd::eval
