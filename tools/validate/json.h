// One validation case's figures as a JSON object, keys in the order they are added (nlohmann writes it).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace fishrl::validate {

// A builder so each case reads as its list of figures: Json().add("n", n).add("error_rms", e).
// Non-finite numbers (a diverged run) print as null.
class Json {
 public:
  template <class T>
  Json& add(const std::string& k, const T& v) {
    j_[k] = v;
    return *this;
  }
  Json& add(const std::string& k, const Json& obj) {
    j_[k] = obj.j_;
    return *this;
  }
  Json& add(const std::string& k, const std::vector<Json>& v) {
    auto& a = j_[k] = nlohmann::ordered_json::array();
    for (const auto& o : v) a.push_back(o.j_);
    return *this;
  }
  std::string str() const { return j_.dump(); }

 private:
  nlohmann::ordered_json j_ = nlohmann::ordered_json::object();
};

}  // namespace fishrl::validate
