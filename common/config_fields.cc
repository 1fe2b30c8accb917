#include "common/config_fields.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <sstream>

#include "common/yaml_keys.h"

namespace ffd {
namespace {

std::string JoinChoices(const std::vector<std::string>& choices) {
  std::string text;
  for (const auto& c : choices) text += (text.empty() ? "" : ", ") + c;
  return text;
}

// Reads a YAML mapping into the fields; every error names file, line and dotted key.
struct Loader : FieldVisitor {
  std::string file, prefix;
  YAML::Node map;
  std::set<std::string> known;
  Loader(std::string f, std::string p, YAML::Node m)
      : file(std::move(f)), prefix(std::move(p)), map(std::move(m)) {}

  YAML::Node Get(const char* key) {
    known.insert(key);
    return map[key];
  }
  [[noreturn]] void Fail(const YAML::Node& node, const char* key, const std::string& what) const {
    throw ConfigError(Where(file, node) + ": " + prefix + key + ": " + what);
  }
  template <class T>
  T As(const YAML::Node& node, const char* key, const std::string& expected) {
    if (!node.IsScalar()) Fail(node, key, "expected " + expected);
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      Fail(node, key, "expected " + expected + ", got '" + node.Scalar() + "'");
    }
  }
  double InRange(const YAML::Node& node, const char* key, double lo, double hi, const char* unit) {
    const double x = As<double>(node, key, "a number");
    if (!(x >= lo && x <= hi))
      Fail(node, key, FormatNumber(x) + " is out of range; valid: " + RangeText(lo, hi, unit));
    return x;
  }
  int64_t IntInRange(const YAML::Node& node, const char* key, int64_t lo, int64_t hi) {
    const long long x = As<long long>(node, key, "an integer");
    if (x < lo || x > hi)
      Fail(node, key,
           std::to_string(x) + " is out of range; valid: [" + std::to_string(lo) + ", " +
               std::to_string(hi) + "]");
    return x;
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char*) override {
    const YAML::Node node = Get(key);
    if (node) v = InRange(node, key, lo, hi, unit);
  }
  void OptNumber(const char* key, std::optional<double>& v, double lo, double hi, const char* unit,
                 const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    if (node.IsNull()) {
      v.reset();
      return;
    }
    v = InRange(node, key, lo, hi, unit);
  }
  void Integer(const char* key, int64_t& v, int64_t lo, int64_t hi, const char*) override {
    const YAML::Node node = Get(key);
    if (node) v = IntInRange(node, key, lo, hi);
  }
  void Boolean(const char* key, bool& v, const char*) override {
    const YAML::Node node = Get(key);
    if (node) v = As<bool>(node, key, "true or false");
  }
  void Text(const char* key, std::string& v, const std::vector<std::string>& choices,
            const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    const std::string s =
        As<std::string>(node, key, choices.empty() ? "a string" : "one of " + JoinChoices(choices));
    if (!choices.empty()) {
      bool ok = false;
      for (const auto& c : choices) ok = ok || c == s;
      if (!ok) Fail(node, key, "'" + s + "' is not valid; choices: " + JoinChoices(choices));
    }
    v = s;
  }
  void Vec3(const char* key, std::array<double, 3>& v, double lo, double hi, const char* unit,
            const char*) override {
    const YAML::Node node = Get(key);
    if (!node) return;
    if (!node.IsSequence() || node.size() != 3)
      Fail(node, key, "expected [x, y, z], each in " + RangeText(lo, hi, unit));
    for (int i = 0; i < 3; ++i) v[i] = InRange(node[i], key, lo, hi, unit);
  }
  void TextList(const char* key, std::vector<std::string>& v, const char*) override {
    const YAML::Node node = Get(key);
    if (!node || node.IsNull()) return;
    if (!node.IsSequence()) Fail(node, key, "expected a list of strings");
    v.clear();
    for (const auto& item : node) v.push_back(As<std::string>(item, key, "a string"));
  }
  void IntegerList(const char* key, std::vector<int64_t>& v, int64_t lo, int64_t hi,
                   const char*) override {
    const YAML::Node node = Get(key);
    if (!node || node.IsNull()) return;
    if (!node.IsSequence()) Fail(node, key, "expected a list of integers");
    v.clear();
    for (const auto& item : node) v.push_back(IntInRange(item, key, lo, hi));
  }
  void Section(const char* key, const char*, const VisitFn& body) override {
    const YAML::Node node = Get(key);
    if (!node || node.IsNull()) return;
    if (!node.IsMap()) Fail(node, key, "expected a mapping");
    Loader child(file, prefix + key + ".", node);
    body(child);
    child.CheckUnknown();
  }
  void CheckUnknown() const {
    for (const auto& kv : map) {
      const std::string key = kv.first.Scalar();
      if (known.count(key)) continue;
      std::string valid;
      for (const auto& k : known) valid += (valid.empty() ? "" : ", ") + k;
      throw ConfigError(Where(file, kv.first) + ": unknown key '" + prefix + key +
                        "'; valid keys: " + valid);
    }
  }
};

struct Checker : FieldVisitor {
  std::string name, prefix;
  Checker(std::string n, std::string p) : name(std::move(n)), prefix(std::move(p)) {}
  [[noreturn]] void Fail(const char* key, const std::string& value, const std::string& valid) {
    throw ConfigError(name + ": " + prefix + key + " = " + value +
                      " is not valid; valid: " + valid);
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char*) override {
    if (!(v >= lo && v <= hi)) Fail(key, FormatNumber(v), RangeText(lo, hi, unit));
  }
  void OptNumber(const char* key, std::optional<double>& v, double lo, double hi, const char* unit,
                 const char* doc) override {
    if (v) Number(key, *v, lo, hi, unit, doc);
  }
  void Integer(const char* key, int64_t& v, int64_t lo, int64_t hi, const char*) override {
    if (v < lo || v > hi)
      Fail(key, std::to_string(v), "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  void Boolean(const char*, bool&, const char*) override {}
  void Text(const char* key, std::string& v, const std::vector<std::string>& choices,
            const char*) override {
    if (choices.empty()) return;
    for (const auto& c : choices)
      if (c == v) return;
    Fail(key, "'" + v + "'", JoinChoices(choices));
  }
  void Vec3(const char* key, std::array<double, 3>& v, double lo, double hi, const char* unit,
            const char* doc) override {
    for (double& x : v) Number(key, x, lo, hi, unit, doc);
  }
  void TextList(const char*, std::vector<std::string>&, const char*) override {}
  void IntegerList(const char* key, std::vector<int64_t>& v, int64_t lo, int64_t hi,
                   const char* doc) override {
    for (int64_t& x : v) Integer(key, x, lo, hi, doc);
  }
  void Section(const char* key, const char*, const VisitFn& body) override {
    Checker child(name, prefix + key + ".");
    body(child);
  }
};

struct JsonWriter : FieldVisitor {
  nlohmann::json* out;
  explicit JsonWriter(nlohmann::json* o) : out(o) {}
  void Number(const char* key, double& v, double, double, const char*, const char*) override {
    (*out)[key] = v;
  }
  void OptNumber(const char* key, std::optional<double>& v, double, double, const char*,
                 const char*) override {
    (*out)[key] = v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  }
  void Integer(const char* key, int64_t& v, int64_t, int64_t, const char*) override {
    (*out)[key] = v;
  }
  void Boolean(const char* key, bool& v, const char*) override { (*out)[key] = v; }
  void Text(const char* key, std::string& v, const std::vector<std::string>&,
            const char*) override {
    (*out)[key] = v;
  }
  void Vec3(const char* key, std::array<double, 3>& v, double, double, const char*,
            const char*) override {
    (*out)[key] = v;
  }
  void TextList(const char* key, std::vector<std::string>& v, const char*) override {
    (*out)[key] = v;
  }
  void IntegerList(const char* key, std::vector<int64_t>& v, int64_t, int64_t,
                   const char*) override {
    (*out)[key] = v;
  }
  void Section(const char* key, const char*, const VisitFn& body) override {
    nlohmann::json child = nlohmann::json::object();
    JsonWriter w(&child);
    body(w);
    (*out)[key] = child;
  }
};

struct MarkdownWriter : FieldVisitor {
  std::string* out;
  std::string prefix;
  MarkdownWriter(std::string* o, std::string p) : out(o), prefix(std::move(p)) {}
  void Row(const char* key, const std::string& def, const std::string& range, const char* unit,
           const char* doc) {
    *out +=
        "| `" + prefix + key + "` | " + def + " | " + range + " | " + unit + " | " + doc + " |\n";
  }
  void Number(const char* key, double& v, double lo, double hi, const char* unit,
              const char* doc) override {
    Row(key, FormatNumber(v), RangeText(lo, hi, ""), unit, doc);
  }
  void OptNumber(const char* key, std::optional<double>& v, double lo, double hi, const char* unit,
                 const char* doc) override {
    Row(key, v ? FormatNumber(*v) : "null (scene)", RangeText(lo, hi, "") + " or null", unit, doc);
  }
  void Integer(const char* key, int64_t& v, int64_t lo, int64_t hi, const char* doc) override {
    Row(key, std::to_string(v), "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "",
        doc);
  }
  void Boolean(const char* key, bool& v, const char* doc) override {
    Row(key, v ? "true" : "false", "true, false", "", doc);
  }
  void Text(const char* key, std::string& v, const std::vector<std::string>& choices,
            const char* doc) override {
    Row(key, v.empty() ? "\"\"" : v, choices.empty() ? "text" : JoinChoices(choices), "", doc);
  }
  void Vec3(const char* key, std::array<double, 3>& v, double lo, double hi, const char* unit,
            const char* doc) override {
    Row(key, "[" + FormatNumber(v[0]) + ", " + FormatNumber(v[1]) + ", " + FormatNumber(v[2]) + "]",
        RangeText(lo, hi, "") + " each", unit, doc);
  }
  void TextList(const char* key, std::vector<std::string>&, const char* doc) override {
    Row(key, "[]", "list of text", "", doc);
  }
  void IntegerList(const char* key, std::vector<int64_t>&, int64_t lo, int64_t hi,
                   const char* doc) override {
    Row(key, "[]", "list, each in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", "",
        doc);
  }
  void Section(const char* key, const char*, const VisitFn& body) override {
    MarkdownWriter child(out, prefix + key + ".");
    body(child);
  }
};

// YAML from the JSON form: one writer fewer to keep in step with the visitor.
void EmitJson(YAML::Emitter& out, const nlohmann::json& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [k, v] : j.items()) {
      out << YAML::Key << k << YAML::Value;
      EmitJson(out, v);
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    out << YAML::Flow << YAML::BeginSeq;
    for (const auto& v : j) EmitJson(out, v);
    out << YAML::EndSeq;
  } else if (j.is_null()) {
    out << YAML::Null;
  } else if (j.is_boolean()) {
    out << j.get<bool>();
  } else if (j.is_number_integer()) {
    out << j.get<int64_t>();
  } else if (j.is_number()) {
    out << FormatNumber(j.get<double>());
  } else {
    out << j.get<std::string>();
  }
}

}  // namespace

std::string Where(const std::string& file, const YAML::Node& node) {
  if (node.Mark().is_null()) return file;
  return file + ":" + std::to_string(node.Mark().line + 1);
}

std::string FormatNumber(double x) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%g", x);
  return buf;
}

std::string RangeText(double lo, double hi, const char* unit) {
  std::string text = "[" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]";
  if (unit && *unit) text += std::string(" ") + unit;
  return text;
}

namespace {

YAML::Node NoDuplicateKeys(const YAML::Node& root, const std::string& name) {
  if (const std::optional<YAML::Node> key = FindDuplicateKey(root))
    throw ConfigError(name + ":" + std::to_string(key->Mark().line + 1) + ": key '" +
                      key->Scalar() + "' given twice");
  return root;
}

}  // namespace

YAML::Node ParseYaml(const std::string& text, const std::string& name) {
  try {
    return NoDuplicateKeys(YAML::Load(text), name);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

YAML::Node ParseYamlFile(const std::string& path) {
  try {
    return NoDuplicateKeys(YAML::LoadFile(path), path);
  } catch (const YAML::BadFile&) {
    throw ConfigError(path + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw ConfigError(path + ":" + std::to_string(e.mark.line + 1) +
                      ": YAML syntax error: " + e.msg);
  }
}

void IntField(FieldVisitor& v, const char* key, int& x, int64_t lo, int64_t hi, const char* doc) {
  int64_t wide = x;
  v.Integer(key, wide, lo, hi, doc);
  x = static_cast<int>(wide);
}

void IntListField(FieldVisitor& v, const char* key, std::vector<int>& x, int64_t lo, int64_t hi,
                  const char* doc) {
  std::vector<int64_t> wide(x.begin(), x.end());
  v.IntegerList(key, wide, lo, hi, doc);
  x.assign(wide.begin(), wide.end());
}

void LoadFields(const YAML::Node& map, const std::string& file, const std::string& prefix,
                const VisitFn& visit) {
  if (!map.IsMap()) throw ConfigError(Where(file, map) + ": expected a YAML mapping");
  Loader loader(file, prefix, map);
  visit(loader);
  loader.CheckUnknown();
}

void CheckFields(const std::string& name, const VisitFn& visit) {
  Checker checker(name, "");
  visit(checker);
}

nlohmann::json FieldsToJson(const VisitFn& visit) {
  nlohmann::json j = nlohmann::json::object();
  JsonWriter writer(&j);
  visit(writer);
  return j;
}

std::string FieldsToYaml(const VisitFn& visit) { return JsonToYaml(FieldsToJson(visit)); }

std::string JsonToYaml(const nlohmann::json& j) {
  YAML::Emitter out;
  EmitJson(out, j);
  return std::string(out.c_str()) + "\n";
}

std::string FieldsMarkdownRows(const VisitFn& visit) {
  std::string out;
  MarkdownWriter writer(&out, "");
  visit(writer);
  return out;
}

void SetYamlPath(YAML::Node root, const std::string& key, const YAML::Node& value) {
  std::vector<std::string> parts;
  std::stringstream ss(key);
  for (std::string part; std::getline(ss, part, '.');) {
    if (part.empty()) throw ConfigError("key '" + key + "': empty part in a dotted key");
    parts.push_back(part);
  }
  if (parts.empty()) throw ConfigError("empty key");
  YAML::Node cur = root;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    const YAML::Node existing = cur[parts[i]];
    if (!existing || !existing.IsMap()) cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
    YAML::Node child = cur[parts[i]];
    cur.reset(child);  // rebind, not assign (Node's operator= writes through)
  }
  cur[parts.back()] = YAML::Clone(value);
}

}  // namespace ffd
