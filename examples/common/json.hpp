#pragma once
// examples/common/json.hpp — a minimal writer for one JSON object, enough for the examples'
// machine-readable output.
//
//   examples::JsonObject json;
//   json.string("status", "solved").number("T", 7.6).numbers("dT", {1.7, 4.2, 1.7});
//   json.objects("solves", {a, b});  // an array of (one-line) objects
//   std::cout << json.str() << "\n";
//
// Numbers keep full precision (they round-trip), non-finite numbers become null (JSON has
// no NaN/Inf), and keys and strings are escaped. Nested values are rendered when added, so
// the writer needs no tree of values.

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace examples {

namespace json {

/// Shortest of %.15g / %.17g that reads back to the same double: "0.1" rather than
/// "0.10000000000000001", yet never lossy.
inline std::string number(double value) {
  if (!std::isfinite(value)) return "null";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.15g", value);
  if (std::strtod(buffer, nullptr) != value) std::snprintf(buffer, sizeof buffer, "%.17g", value);
  return buffer;
}

inline std::string quote(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char escaped[8];
          std::snprintf(escaped, sizeof escaped, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          out += escaped;
        } else {
          out += c;  // UTF-8 passes through unchanged, which JSON allows
        }
    }
  }
  return out + "\"";
}

inline std::string array(const std::vector<double>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + number(values[i]);
  return out + "]";
}

inline std::string booleans(const std::vector<bool>& values) {
  std::string out = "[";
  for (std::size_t i = 0; i < values.size(); ++i) out += std::string(i ? ", " : "") + (values[i] ? "true" : "false");
  return out + "]";
}

inline std::string array(const std::vector<std::vector<double>>& rows) {
  std::string out = "[";
  for (std::size_t i = 0; i < rows.size(); ++i) out += (i ? ", " : "") + array(rows[i]);
  return out + "]";
}

}  // namespace json

class JsonObject {
 public:
  // Named adders rather than one overloaded add(): a string literal would silently pick
  // an add(bool) overload.
  JsonObject& number(std::string_view key, double value) { return raw(key, json::number(value)); }
  JsonObject& integer(std::string_view key, long long value) { return raw(key, std::to_string(value)); }
  JsonObject& boolean(std::string_view key, bool value) { return raw(key, value ? "true" : "false"); }
  JsonObject& string(std::string_view key, std::string_view value) { return raw(key, json::quote(value)); }
  JsonObject& numbers(std::string_view key, const std::vector<double>& values) { return raw(key, json::array(values)); }
  JsonObject& rows(std::string_view key, const std::vector<std::vector<double>>& values) {
    return raw(key, json::array(values));
  }
  JsonObject& booleans(std::string_view key, const std::vector<bool>& values) { return raw(key, json::booleans(values)); }
  JsonObject& object(std::string_view key, const JsonObject& value) { return raw(key, value.str(false)); }
  /// An array of objects, each rendered on one line.
  JsonObject& objects(std::string_view key, const std::vector<JsonObject>& values) {
    std::string out = "[";
    for (std::size_t i = 0; i < values.size(); ++i) out += (i ? ", " : "") + values[i].str(false);
    return raw(key, out + "]");
  }

  /// One member per line when `multiline`, otherwise everything on one line.
  std::string str(bool multiline = true) const {
    const char* separator = multiline ? ",\n  " : ", ";
    std::string out = multiline ? "{\n  " : "{";
    for (std::size_t i = 0; i < members_.size(); ++i)
      out += (i ? separator : "") + json::quote(members_[i].first) + ": " + members_[i].second;
    return out + (multiline ? "\n}" : "}");
  }

 private:
  JsonObject& raw(std::string_view key, std::string rendered) {
    members_.emplace_back(std::string(key), std::move(rendered));
    return *this;
  }
  std::vector<std::pair<std::string, std::string>> members_;
};

}  // namespace examples
