#include "args.hpp"

#include <algorithm>

namespace lvo::cli {

namespace {
const OptionSpec* find_long(const std::vector<OptionSpec>& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.long_name == name) return &s;
  return nullptr;
}
const OptionSpec* find_short(const std::vector<OptionSpec>& specs, char c) {
  for (const auto& s : specs)
    if (s.short_name == c) return &s;
  return nullptr;
}
std::string known_list(const std::vector<OptionSpec>& specs) {
  std::string out;
  for (const auto& s : specs) out += (out.empty() ? "--" : ", --") + s.long_name;
  return out;
}
}  // namespace

Args::Args(const std::vector<std::string>& argv, const std::vector<OptionSpec>& specs) {
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& a = argv[i];
    if (a.size() < 2 || a[0] != '-' || a == "--") {
      if (a == "--") {
        positionals_.insert(positionals_.end(), argv.begin() + static_cast<long>(i) + 1, argv.end());
        break;
      }
      positionals_.push_back(a);
      continue;
    }
    const OptionSpec* spec = nullptr;
    std::optional<std::string> inline_value;
    if (a[1] == '-') {
      std::string name = a.substr(2);
      if (const size_t eq = name.find('='); eq != std::string::npos) {
        inline_value = name.substr(eq + 1);
        name = name.substr(0, eq);
      }
      spec = find_long(specs, name);
      if (!spec) throw UsageError{"unknown option --" + name + " (known: " + known_list(specs) + ")"};
    } else {
      spec = find_short(specs, a[1]);
      if (!spec || a.size() != 2) throw UsageError{"unknown option " + a + " (known: " + known_list(specs) + ")"};
    }
    if (!spec->takes_value) {
      if (inline_value) throw UsageError{"option --" + spec->long_name + " takes no value"};
      values_.insert_or_assign(spec->long_name, std::string(1, '1'));  // not = "1": GCC 12 -Wrestrict false positive
      continue;
    }
    if (inline_value) {
      values_[spec->long_name] = *inline_value;
    } else {
      if (i + 1 >= argv.size()) throw UsageError{"option --" + spec->long_name + " needs a value (" + spec->value_name + ")"};
      values_[spec->long_name] = argv[++i];
    }
  }
}

std::optional<std::string> Args::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

std::string Args::require(const std::string& name) const {
  auto v = get(name);
  if (!v || v->empty()) throw UsageError{"missing required option --" + name};
  return *v;
}

double Args::get_double(const std::string& name, double fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  try {
    size_t pos = 0;
    const double d = std::stod(*v, &pos);
    if (pos == v->size()) return d;
  } catch (...) {
  }
  throw UsageError{"option --" + name + ": expected a number, got '" + *v + "'"};
}

long long Args::get_int(const std::string& name, long long fallback) const {
  auto v = get(name);
  if (!v) return fallback;
  try {
    size_t pos = 0;
    const long long i = std::stoll(*v, &pos);
    if (pos == v->size()) return i;
  } catch (...) {
  }
  throw UsageError{"option --" + name + ": expected an integer, got '" + *v + "'"};
}

std::string format_options(const std::vector<OptionSpec>& specs) {
  std::string out;
  for (const auto& s : specs) {
    std::string left = "  ";
    left += s.short_name ? std::string("-") + s.short_name + ", " : "    ";
    left += "--" + s.long_name + (s.takes_value ? " " + s.value_name : "");
    if (left.size() < 30) left.resize(30, ' ');
    else left += "  ";
    out += left + s.help + "\n";
  }
  return out;
}

}  // namespace lvo::cli
