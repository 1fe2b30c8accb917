#include "detector/json_lite.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace ffd::detector {
namespace {

const char* TypeName(Json::Type t) {
  switch (t) {
    case Json::Type::kNull:
      return "null";
    case Json::Type::kBool:
      return "bool";
    case Json::Type::kNumber:
      return "number";
    case Json::Type::kString:
      return "string";
    case Json::Type::kArray:
      return "array";
    case Json::Type::kObject:
      return "object";
  }
  return "?";
}

void Expect(Json::Type want, Json::Type got) {
  if (want != got) {
    throw std::runtime_error(std::string("json: expected ") + TypeName(want) + ", got " +
                             TypeName(got));
  }
}

void DumpString(const std::string& s, std::string* out) {
  out->push_back('"');
  for (unsigned char c : s) {
    switch (c) {
      case '"':
        *out += "\\\"";
        break;
      case '\\':
        *out += "\\\\";
        break;
      case '\n':
        *out += "\\n";
        break;
      case '\t':
        *out += "\\t";
        break;
      case '\r':
        *out += "\\r";
        break;
      default:
        if (c < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          *out += buf;
        } else {
          out->push_back(static_cast<char>(c));
        }
    }
  }
  out->push_back('"');
}

void DumpTo(const Json& j, std::string* out) {
  switch (j.type()) {
    case Json::Type::kNull:
      *out += "null";
      break;
    case Json::Type::kBool:
      *out += j.AsBool() ? "true" : "false";
      break;
    case Json::Type::kNumber:
      *out += j.NumberLiteral();
      break;
    case Json::Type::kString:
      DumpString(j.AsString(), out);
      break;
    case Json::Type::kArray: {
      out->push_back('[');
      bool first = true;
      for (const Json& item : j.Items()) {
        if (!first) out->push_back(',');
        first = false;
        DumpTo(item, out);
      }
      out->push_back(']');
      break;
    }
    case Json::Type::kObject: {
      out->push_back('{');
      bool first = true;
      for (const auto& [key, value] : j.Members()) {
        if (!first) out->push_back(',');
        first = false;
        DumpString(key, out);
        out->push_back(':');
        DumpTo(value, out);
      }
      out->push_back('}');
      break;
    }
  }
}

class Parser {
 public:
  explicit Parser(const std::string& text) : s_(text) {}

  Json ParseDocument() {
    Json value = ParseValue(0);
    SkipSpace();
    if (pos_ != s_.size()) Fail("trailing characters");
    return value;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error("json: " + what + " at byte " + std::to_string(pos_));
  }
  void SkipSpace() {
    while (pos_ < s_.size() &&
           (s_[pos_] == ' ' || s_[pos_] == '\n' || s_[pos_] == '\t' || s_[pos_] == '\r')) {
      ++pos_;
    }
  }
  char Peek() {
    SkipSpace();
    if (pos_ >= s_.size()) Fail("unexpected end");
    return s_[pos_];
  }
  void Consume(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++pos_;
  }
  bool ConsumeWord(const char* word) {
    const std::string w(word);
    if (s_.compare(pos_, w.size(), w) == 0) {
      pos_ += w.size();
      return true;
    }
    return false;
  }

  Json ParseValue(int depth) {
    if (depth > 64) Fail("nesting too deep");
    const char c = Peek();
    if (c == '{') return ParseObject(depth);
    if (c == '[') return ParseArray(depth);
    if (c == '"') return Json::String(ParseString());
    if (ConsumeWord("true")) return Json::Bool(true);
    if (ConsumeWord("false")) return Json::Bool(false);
    if (ConsumeWord("null")) return Json();
    return ParseNumber();
  }

  Json ParseObject(int depth) {
    Consume('{');
    Json obj = Json::Object();
    if (Peek() == '}') {
      ++pos_;
      return obj;
    }
    while (true) {
      if (Peek() != '"') Fail("expected a string key");
      std::string key = ParseString();
      Consume(':');
      if (obj.Find(key) != nullptr) Fail("duplicate key \"" + key + "\"");
      obj.Set(key, ParseValue(depth + 1));
      const char c = Peek();
      ++pos_;
      if (c == '}') return obj;
      if (c != ',') Fail("expected ',' or '}'");
    }
  }

  Json ParseArray(int depth) {
    Consume('[');
    Json arr = Json::Array();
    if (Peek() == ']') {
      ++pos_;
      return arr;
    }
    while (true) {
      arr.Push(ParseValue(depth + 1));
      const char c = Peek();
      ++pos_;
      if (c == ']') return arr;
      if (c != ',') Fail("expected ',' or ']'");
    }
  }

  std::string ParseString() {
    Consume('"');
    std::string out;
    while (true) {
      if (pos_ >= s_.size()) Fail("unterminated string");
      const char c = s_[pos_++];
      if (c == '"') return out;
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (pos_ >= s_.size()) Fail("unterminated escape");
      const char e = s_[pos_++];
      switch (e) {
        case '"':
          out.push_back('"');
          break;
        case '\\':
          out.push_back('\\');
          break;
        case '/':
          out.push_back('/');
          break;
        case 'b':
          out.push_back('\b');
          break;
        case 'f':
          out.push_back('\f');
          break;
        case 'n':
          out.push_back('\n');
          break;
        case 'r':
          out.push_back('\r');
          break;
        case 't':
          out.push_back('\t');
          break;
        case 'u': {
          if (pos_ + 4 > s_.size()) Fail("short \\u escape");
          const unsigned code =
              static_cast<unsigned>(std::strtoul(s_.substr(pos_, 4).c_str(), nullptr, 16));
          pos_ += 4;
          // UTF-8 encode (surrogate pairs are not combined: headers we write are ASCII).
          if (code < 0x80) {
            out.push_back(static_cast<char>(code));
          } else if (code < 0x800) {
            out.push_back(static_cast<char>(0xC0 | (code >> 6)));
            out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
          } else {
            out.push_back(static_cast<char>(0xE0 | (code >> 12)));
            out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
          }
          break;
        }
        default:
          Fail("bad escape");
      }
    }
  }

  Json ParseNumber() {
    const size_t start = pos_;
    while (pos_ < s_.size() &&
           (std::isdigit(static_cast<unsigned char>(s_[pos_])) || s_[pos_] == '-' ||
            s_[pos_] == '+' || s_[pos_] == '.' || s_[pos_] == 'e' || s_[pos_] == 'E')) {
      ++pos_;
    }
    if (start == pos_) Fail("unexpected character");
    const std::string lit = s_.substr(start, pos_ - start);
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(lit.c_str(), &end);
    if (end != lit.c_str() + lit.size() || errno == ERANGE) Fail("bad number '" + lit + "'");
    if (lit.find_first_of(".eE") == std::string::npos) {
      errno = 0;
      const long long i = std::strtoll(lit.c_str(), &end, 10);
      if (errno == ERANGE) Fail("integer out of range '" + lit + "'");
      return Json::Integer(i);
    }
    return Json::Number(x);
  }

  const std::string& s_;
  size_t pos_ = 0;
};

}  // namespace

Json Json::Bool(bool b) {
  Json j;
  j.type_ = Type::kBool;
  j.bool_ = b;
  return j;
}
Json Json::Number(double x) {
  Json j;
  j.type_ = Type::kNumber;
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  j.text_ = buf;
  return j;
}
Json Json::Integer(int64_t x) {
  Json j;
  j.type_ = Type::kNumber;
  j.text_ = std::to_string(x);
  return j;
}
Json Json::String(std::string s) {
  Json j;
  j.type_ = Type::kString;
  j.text_ = std::move(s);
  return j;
}
Json Json::Array() {
  Json j;
  j.type_ = Type::kArray;
  return j;
}
Json Json::Object() {
  Json j;
  j.type_ = Type::kObject;
  return j;
}

const std::string& Json::AsString() const {
  Expect(Type::kString, type_);
  return text_;
}
int64_t Json::AsInt() const {
  Expect(Type::kNumber, type_);
  char* end = nullptr;
  errno = 0;
  const long long i = std::strtoll(text_.c_str(), &end, 10);
  if (end != text_.c_str() + text_.size() || errno == ERANGE) {
    throw std::runtime_error("json: expected an integer, got " + text_);
  }
  return i;
}
double Json::AsDouble() const {
  Expect(Type::kNumber, type_);
  return std::strtod(text_.c_str(), nullptr);
}
bool Json::AsBool() const {
  Expect(Type::kBool, type_);
  return bool_;
}
const std::vector<Json>& Json::Items() const {
  Expect(Type::kArray, type_);
  return items_;
}
const std::vector<std::pair<std::string, Json>>& Json::Members() const {
  Expect(Type::kObject, type_);
  return members_;
}
const Json* Json::Find(const std::string& key) const {
  Expect(Type::kObject, type_);
  for (const auto& [k, v] : members_) {
    if (k == key) return &v;
  }
  return nullptr;
}
void Json::Push(Json value) {
  Expect(Type::kArray, type_);
  items_.push_back(std::move(value));
}
void Json::Set(const std::string& key, Json value) {
  Expect(Type::kObject, type_);
  for (auto& [k, v] : members_) {
    if (k == key) {
      v = std::move(value);
      return;
    }
  }
  members_.emplace_back(key, std::move(value));
}

std::string Json::Dump() const {
  std::string out;
  DumpTo(*this, &out);
  return out;
}

Json Json::Parse(const std::string& text) { return Parser(text).ParseDocument(); }

}  // namespace ffd::detector
