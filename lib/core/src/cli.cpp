#include "idem/core/cli.hpp"

#include <algorithm>
#include <cctype>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::cli {

std::string Parsed::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() || it->second.empty() ? fallback : it->second.back();
}

std::vector<std::string> Parsed::all(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

namespace {
const Flag* find_long(const std::vector<Flag>& flags, const std::string& name) {
  for (const auto& f : flags)
    if (f.name == name) return &f;
  return nullptr;
}
const Flag* find_short(const std::vector<Flag>& flags, char c) {
  for (const auto& f : flags)
    if (f.short_name && f.short_name == c) return &f;
  return nullptr;
}
[[noreturn]] void unknown(const std::vector<Flag>& flags, const std::string& given) {
  std::vector<std::string> names;
  for (const auto& f : flags) {
    names.push_back("--" + f.name);
    if (f.short_name) names.push_back(std::string("-") + f.short_name);
  }
  throw UsageError(cat("unknown option '", given, "'", did_you_mean(given, names),
                       " (see --help)"));
}
}  // namespace

Parsed parse(const std::vector<Flag>& flags, const std::vector<std::string>& args) {
  Parsed out;
  bool options_done = false;
  auto store = [&](const Flag& f, const std::string& value, const std::string& spelled) {
    auto& v = out.values_[f.name];
    if (!v.empty() && !f.repeatable)
      throw UsageError(cat("option '", spelled, "' given more than once"));
    v.push_back(value);
    out.ordered_.emplace_back(f.name, value);
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    if (options_done || a.size() < 2 || a[0] != '-' ||
        (a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      out.positional_.push_back(a);
      continue;
    }
    if (a == "--") {
      options_done = true;
      continue;
    }
    const Flag* f = nullptr;
    std::string value;
    bool has_inline = false;
    std::string spelled = a;
    if (a[1] == '-') {
      std::string name = a.substr(2);
      const auto eq = name.find('=');
      if (eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        has_inline = true;
        spelled = "--" + name;
      }
      f = find_long(flags, name);
      if (!f) unknown(flags, spelled);
    } else {
      f = find_short(flags, a[1]);
      spelled = a.substr(0, 2);
      if (!f) unknown(flags, spelled);
      if (a.size() > 2) {
        if (f->value_name.empty())
          throw UsageError(cat("option '", spelled, "' takes no value (got '", a, "')"));
        value = a.substr(2);
        has_inline = true;
      }
    }
    if (f->value_name.empty()) {
      if (has_inline) throw UsageError(cat("option '", spelled, "' takes no value"));
      store(*f, "", spelled);
    } else {
      if (!has_inline) {
        if (i + 1 >= args.size())
          throw UsageError(cat("option '", spelled, "' needs a value (", f->value_name, ")"));
        value = args[++i];
      }
      store(*f, value, spelled);
    }
  }
  return out;
}

std::string format_flags(const std::vector<Flag>& flags) {
  std::vector<std::string> left;
  size_t width = 0;
  for (const auto& f : flags) {
    std::string l = f.short_name ? cat("  -", f.short_name, ", --", f.name) : cat("      --", f.name);
    if (!f.value_name.empty()) l += " " + f.value_name;
    width = std::max(width, l.size());
    left.push_back(l);
  }
  std::string out;
  for (size_t i = 0; i < flags.size(); ++i) {
    out += left[i] + std::string(width + 2 - left[i].size(), ' ') + flags[i].help + "\n";
  }
  return out;
}

}  // namespace idem::cli
