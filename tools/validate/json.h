// A tiny ordered JSON object writer for the validation figures (one object per case).
#pragma once
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>
#include <vector>

namespace fishrl::validate {

class Json {
 public:
  Json& add(const std::string& k, double v) { return raw(k, num(v)); }
  Json& add(const std::string& k, int v) { return raw(k, std::to_string(v)); }
  Json& add(const std::string& k, long v) { return raw(k, std::to_string(v)); }
  Json& add(const std::string& k, bool v) { return raw(k, v ? "true" : "false"); }
  Json& add(const std::string& k, const char* v) { return raw(k, quote(v)); }
  Json& add(const std::string& k, const std::string& v) { return raw(k, quote(v)); }
  Json& add(const std::string& k, const std::vector<double>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v[i]);
    return raw(k, s + "]");
  }
  Json& add(const std::string& k, const Json& obj) { return raw(k, obj.str()); }
  Json& add(const std::string& k, const std::vector<Json>& v) {
    std::string s = "[";
    for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i].str();
    return raw(k, s + "]");
  }
  Json& raw(const std::string& k, const std::string& v) {
    kv_.emplace_back(k, v);
    return *this;
  }
  std::string str() const {
    std::string s = "{";
    for (std::size_t i = 0; i < kv_.size(); ++i) {
      if (i) s += ", ";
      s += quote(kv_[i].first);
      s += ": ";
      s += kv_[i].second;
    }
    return s + "}";
  }
  // quote(s) = "s" (built by appends: GCC 12 warns falsely on operator+ with literals).
  static std::string quote(const std::string& v) {
    std::string s;
    s.reserve(v.size() + 2);
    s += '"';
    s += v;
    s += '"';
    return s;
  }
  static std::string num(double v) {
    if (!std::isfinite(v)) return "null";
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return b;
  }

 private:
  std::vector<std::pair<std::string, std::string>> kv_;
};

}  // namespace fishrl::validate
