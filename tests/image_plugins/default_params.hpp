#pragma once
// Parameter values as the host would pass them: every declared parameter at its default, with
// optional overrides. Lets tests build algorithms exactly as the plugins do.
#include <map>
#include <string>
#include <vector>

#include "lvo/sdk/plugin.hpp"

namespace lvo::test {

class DefaultParams {
 public:
  explicit DefaultParams(std::vector<lvo::sdk::ParamSpec> specs, std::map<std::string, double> numbers = {},
                         std::map<std::string, std::string> strings = {})
      : specs_(std::move(specs)), strings_(std::move(strings)) {
    for (const lvo::sdk::ParamSpec& s : specs_) {
      lvo_param_value v{};
      v.name = s.name.c_str();
      v.type = s.type;
      const auto it = numbers.find(s.name);
      const double number = it != numbers.end() ? it->second : s.default_number;
      v.int_value = static_cast<int64_t>(number);
      v.double_value = number;
      const auto st = strings_.find(s.name);
      v.string_value = st != strings_.end() ? st->second.c_str() : s.default_string.c_str();
      values_.push_back(v);
    }
  }
  DefaultParams(const DefaultParams&) = delete;  // values_ point into specs_ and strings_
  DefaultParams& operator=(const DefaultParams&) = delete;

  lvo::sdk::Params params() const { return lvo::sdk::Params(values_.data(), static_cast<uint32_t>(values_.size())); }
  const std::vector<lvo::sdk::ParamSpec>& specs() const { return specs_; }

 private:
  std::vector<lvo::sdk::ParamSpec> specs_;
  std::map<std::string, std::string> strings_;
  std::vector<lvo_param_value> values_;
};

}  // namespace lvo::test
