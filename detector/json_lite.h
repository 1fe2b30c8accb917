// A minimal JSON value, reader and writer: enough for safetensors headers (objects, arrays,
// strings, integers, numbers, true/false/null). Object keys keep their order. No torch, no deps.
#ifndef FFD_DETECTOR_JSON_LITE_H_
#define FFD_DETECTOR_JSON_LITE_H_

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace ffd::detector {

class Json {
 public:
  enum class Type { kNull, kBool, kNumber, kString, kArray, kObject };

  Json() = default;
  static Json Bool(bool b);
  static Json Number(double x);
  static Json Integer(int64_t x);
  static Json String(std::string s);
  static Json Array();
  static Json Object();

  Type type() const { return type_; }
  bool IsObject() const { return type_ == Type::kObject; }
  bool IsArray() const { return type_ == Type::kArray; }
  bool IsString() const { return type_ == Type::kString; }
  bool IsNumber() const { return type_ == Type::kNumber; }

  // Accessors throw std::runtime_error naming the expected type when the value has another.
  const std::string& AsString() const;
  int64_t AsInt() const;  // integral numbers only
  double AsDouble() const;
  bool AsBool() const;
  const std::string& NumberLiteral() const { return text_; }         // JSON text of a number
  const std::vector<Json>& Items() const;                            // array
  const std::vector<std::pair<std::string, Json>>& Members() const;  // object
  const Json* Find(const std::string& key) const;                    // object; nullptr if absent

  void Push(Json value);                         // array
  void Set(const std::string& key, Json value);  // object: replaces or appends

  std::string Dump() const;  // compact
  // Parses the whole text; throws std::runtime_error with the byte offset on malformed input.
  static Json Parse(const std::string& text);

 private:
  Type type_ = Type::kNull;
  bool bool_ = false;
  std::string text_;  // string value, or the number's literal text (exact for integers)
  std::vector<Json> items_;
  std::vector<std::pair<std::string, Json>> members_;
};

}  // namespace ffd::detector

#endif  // FFD_DETECTOR_JSON_LITE_H_
