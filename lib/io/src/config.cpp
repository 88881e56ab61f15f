#include "idem/io/config.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::config {

namespace fs = std::filesystem;

// The resolved configuration: what every read produced, in declaration order, with comments.
struct ResolvedNode {
  enum class Kind { kEmpty, kValue, kMap, kList } kind = Kind::kEmpty;
  YAML::Node value;
  std::string comment;
  std::vector<std::pair<std::string, std::unique_ptr<ResolvedNode>>> children;
  std::vector<std::unique_ptr<ResolvedNode>> items;

  ResolvedNode* child(const std::string& key) {
    for (auto& c : children)
      if (c.first == key) return c.second.get();
    children.emplace_back(key, std::make_unique<ResolvedNode>());
    return children.back().second.get();
  }
};

// ---------------------------------------------------------------------------------- helpers

std::string format_number(double v) {
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  if (std::isnan(v)) return ".nan";
  if (std::floor(v) == v && std::fabs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

std::string Origin::describe() const {
  if (line > 0) return cat(source, ", line ", line, ", column ", column);
  return source.empty() ? std::string("default") : source;
}

namespace {

std::string join_path(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}

std::string node_kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: return "a map";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return cat("'", n.Scalar(), "'");
    default: return "nothing";
  }
}

void merge_into(YAML::Node dst, const YAML::Node& src) {
  // dst and src are maps. Maps merge key by key; anything else replaces.
  for (auto it = src.begin(); it != src.end(); ++it) {
    const std::string key = it->first.Scalar();
    YAML::Node existing = dst[key];
    if (existing.IsDefined() && existing.IsMap() && it->second.IsMap()) {
      merge_into(existing, it->second);
    } else {
      dst[key] = YAML::Clone(it->second);
    }
  }
}

bool parse_double_text(const std::string& raw, double& out) {
  const std::string t = trim(raw);
  if (t == ".inf" || t == "+.inf" || t == ".Inf" || t == "inf" || t == "+inf") {
    out = std::numeric_limits<double>::infinity();
    return true;
  }
  if (t == "-.inf" || t == "-.Inf" || t == "-inf") {
    out = -std::numeric_limits<double>::infinity();
    return true;
  }
  if (t.empty()) return false;
  char* end = nullptr;
  errno = 0;
  out = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return false;
  if (std::isnan(out)) return false;
  return true;
}

std::string spec_comment(const Spec& spec, const std::string& extra = "") {
  std::vector<std::string> parts;
  if (!spec.unit.empty()) parts.push_back(spec.unit);
  if (!spec.range.unbounded()) parts.push_back(spec.range.describe());
  if (!extra.empty()) parts.push_back(extra);
  if (!spec.doc.empty()) parts.push_back(spec.doc);
  return join(parts, "; ");
}

}  // namespace

// ------------------------------------------------------------------------------------ Range

Range Range::greater_than(double lo) {
  Range r;
  r.has_lo_ = true;
  r.lo_ = lo;
  r.lo_open_ = true;
  return r;
}
Range Range::at_least(double lo) {
  Range r;
  r.has_lo_ = true;
  r.lo_ = lo;
  return r;
}
Range Range::at_most(double hi) {
  Range r;
  r.has_hi_ = true;
  r.hi_ = hi;
  return r;
}
Range Range::less_than(double hi) {
  Range r = at_most(hi);
  r.hi_open_ = true;
  return r;
}
Range Range::closed(double lo, double hi) {
  Range r = at_least(lo);
  r.has_hi_ = true;
  r.hi_ = hi;
  return r;
}
Range Range::open_closed(double lo, double hi) {
  Range r = greater_than(lo);
  r.has_hi_ = true;
  r.hi_ = hi;
  return r;
}

Range Range::values(std::vector<double> allowed) {
  Range r;
  r.interval_ = false;
  r.values_ = std::move(allowed);
  return r;
}
Range Range::or_value(double v) const {
  Range r = *this;
  r.values_.push_back(v);
  return r;
}

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (std::find(values_.begin(), values_.end(), v) != values_.end()) return true;
  if (!interval_) return false;
  if (has_lo_ && (lo_open_ ? !(v > lo_) : !(v >= lo_))) return false;
  if (has_hi_ && (hi_open_ ? !(v < hi_) : !(v <= hi_))) return false;
  return true;
}

std::string Range::describe() const {
  if (unbounded()) return "any";
  std::vector<std::string> parts;
  for (double v : values_) parts.push_back(format_number(v));
  if (has_lo_ && has_hi_)
    parts.push_back(cat("in ", lo_open_ ? "(" : "[", format_number(lo_), ", ", format_number(hi_),
                        hi_open_ ? ")" : "]"));
  else if (has_lo_)
    parts.push_back(cat(lo_open_ ? "> " : ">= ", format_number(lo_)));
  else if (has_hi_)
    parts.push_back(cat(hi_open_ ? "< " : "<= ", format_number(hi_)));
  return join(parts, " or ");
}

std::string out_of_range(double value, const Spec& spec) {
  return cat("value ", format_number(value), " is out of range; allowed: ", spec.range.describe(),
             spec.unit.empty() ? "" : " " + spec.unit);
}

// --------------------------------------------------------------------------------- Document

Document::Document() : user_(YAML::NodeType::Map), resolved_(std::make_unique<ResolvedNode>()) {
  resolved_->kind = ResolvedNode::Kind::kMap;
}
Document::~Document() = default;

void Document::merge_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) {
    std::error_code ec;
    if (!fs::exists(path, ec))
      throw IoError(cat("cannot read configuration '", path, "': no such file"));
    throw IoError(cat("cannot read configuration '", path, "': permission denied or not a file"));
  }
  std::stringstream ss;
  ss << in.rdbuf();
  files_.push_back(path);
  merge_text(ss.str(), path);
}

void Document::merge_text(const std::string& text, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(cat(source, ", line ", e.mark.line + 1, ", column ", e.mark.column + 1,
                          ": YAML syntax error: ", e.msg));
  }
  if (node.IsNull() || !node.IsDefined()) return;  // an empty file
  if (!node.IsMap())
    throw ConfigError(cat(source, ": the top level must be a map of sections (like 'simulate:'), got ",
                          node_kind(node)));
  const bool from_file = std::find(files_.begin(), files_.end(), source) != files_.end();
  record_origins(node, "", source, from_file, true);
  merge_into(user_, node);
}

void Document::record_origins(const YAML::Node& node, const std::string& path,
                              const std::string& source, bool from_file, bool with_lines) {
  auto origin_of = [&](const YAML::Mark& m) {
    Origin o;
    o.source = source;
    o.from_file = from_file;
    if (with_lines && !m.is_null()) {
      o.line = m.line + 1;
      o.column = m.column + 1;
    }
    return o;
  };
  if (node.IsMap()) {
    std::set<std::string> seen;
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar())
        throw ConfigError(cat(origin_of(it->first.Mark()).describe(), ": a key must be a plain name"));
      const std::string key = it->first.Scalar();
      const std::string p = join_path(path, key);
      if (!seen.insert(key).second)
        throw ConfigError(cat("duplicate key '", p, "' (", origin_of(it->first.Mark()).describe(), ")"));
      key_origins_[p] = origin_of(it->first.Mark());
      value_origins_[p] = origin_of(it->second.Mark());
      record_origins(it->second, p, source, from_file, with_lines);
    }
  } else if (node.IsSequence()) {
    for (size_t i = 0; i < node.size(); ++i) {
      const std::string p = cat(path, "[", i, "]");
      key_origins_[p] = value_origins_[p] = origin_of(node[i].Mark());
      record_origins(node[i], p, source, from_file, with_lines);
    }
  }
}

void Document::apply_set(const std::string& assignment, const std::string& source_in) {
  const std::string source = source_in.empty() ? "--set " + assignment : source_in;
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError(cat(source, ": expected section.key=value"));
  const std::string path = trim(assignment.substr(0, eq));
  const std::string text = assignment.substr(eq + 1);
  if (trim(text).empty()) throw ConfigError(cat(source, ": no value after '='"));
  YAML::Node value;
  try {
    value = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(cat(source, ": cannot parse the value '", text, "': ", e.msg));
  }
  // Walk (creating maps) to the parent of the last component.
  struct Step { std::string key; std::vector<size_t> indices; };
  std::vector<Step> steps;
  for (const auto& part : split(path, '.')) {
    Step s;
    std::string p = part;
    while (!p.empty() && p.back() == ']') {
      const auto open = p.rfind('[');
      if (open == std::string::npos) throw ConfigError(cat(source, ": bad index in '", part, "'"));
      const std::string idx = p.substr(open + 1, p.size() - open - 2);
      char* end = nullptr;
      const long i = std::strtol(idx.c_str(), &end, 10);
      if (idx.empty() || *end || i < 0) throw ConfigError(cat(source, ": bad index '", idx, "'"));
      s.indices.insert(s.indices.begin(), static_cast<size_t>(i));
      p = p.substr(0, open);
    }
    if (p.empty()) throw ConfigError(cat(source, ": empty key in '", path, "'"));
    s.key = p;
    steps.push_back(s);
  }
  YAML::Node cur;
  cur.reset(user_);
  std::string walked;
  for (size_t si = 0; si < steps.size(); ++si) {
    const Step& s = steps[si];
    const bool last = si + 1 == steps.size();
    if (!cur.IsMap()) {
      if (cur.IsNull()) {
        cur = YAML::Node(YAML::NodeType::Map);
      } else {
        throw ConfigError(cat(source, ": cannot set '", path, "': '", walked, "' is ", node_kind(cur),
                              ", not a map"));
      }
    }
    walked = join_path(walked, s.key);
    if (!key_origins_.count(walked)) {
      Origin o;
      o.source = source;
      key_origins_[walked] = o;
    }
    if (last && s.indices.empty()) {
      cur[s.key] = value;
      break;
    }
    YAML::Node next = cur[s.key];
    if (!next.IsDefined() || next.IsNull()) {
      if (!s.indices.empty())
        throw ConfigError(cat(source, ": cannot set '", path, "': there is no list '", walked, "'"));
      cur[s.key] = YAML::Node(YAML::NodeType::Map);
      next = cur[s.key];
    }
    for (size_t k = 0; k < s.indices.size(); ++k) {
      const size_t i = s.indices[k];
      if (!next.IsSequence() || i >= next.size())
        throw ConfigError(cat(source, ": cannot set '", path, "': '", walked, "' has no item ", i));
      walked = cat(walked, "[", i, "]");
      if (last && k + 1 == s.indices.size()) {
        next[i] = value;
        goto done;
      }
      YAML::Node item = next[i];
      next.reset(item);
    }
    cur.reset(next);
  }
done:
  Origin o;
  o.source = source;
  key_origins_[path] = value_origins_[path] = o;
  record_origins(value, path, source, false, false);
}

Section Document::root() { return Section(this, "", user_, resolved_.get()); }

void Document::allow_foreign_sections(const std::vector<std::string>& names) {
  for (const auto& n : names) {
    foreign_.insert(n);
    auto& d = declared_[""];
    if (std::find(d.begin(), d.end(), n) == d.end()) d.push_back(n);
  }
}

Origin Document::key_origin(const std::string& path) const {
  auto it = key_origins_.find(path);
  return it == key_origins_.end() ? Origin{} : it->second;
}

Origin Document::value_origin(const std::string& path) const {
  auto it = value_origins_.find(path);
  return it == value_origins_.end() ? Origin{} : it->second;
}

void Document::check_unused_in(const YAML::Node& node, const std::string& path,
                               std::vector<std::string>& problems) const {
  if (!node.IsMap()) return;
  auto d = declared_.find(path);
  if (d == declared_.end()) return;  // read as a value: its reader checked the type
  const auto& valid = d->second;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    const std::string p = join_path(path, key);
    if (std::find(valid.begin(), valid.end(), key) == valid.end()) {
      std::string hint = did_you_mean(key, valid);
      if (hint.empty())
        hint = valid.empty() ? std::string("; this section takes no keys")
                             : cat("; valid keys here: ", join(valid));
      problems.push_back(cat("unknown key '", p, "' (", key_origin(p).describe(), ")", hint));
      continue;
    }
    if (path.empty() && foreign_.count(key)) continue;
    if (it->second.IsMap()) {
      check_unused_in(it->second, p, problems);
    } else if (it->second.IsSequence()) {
      for (size_t i = 0; i < it->second.size(); ++i)
        check_unused_in(it->second[i], cat(p, "[", i, "]"), problems);
    }
  }
}

void Document::check_unused() const {
  std::vector<std::string> problems;
  check_unused_in(user_, "", problems);
  if (problems.empty()) return;
  if (problems.size() == 1) throw ConfigError(problems[0]);
  throw ConfigError(cat(problems.size(), " configuration problems:\n  ", join(problems, "\n  ")));
}

namespace {

// The resolved tree is written line by line: YAML::Emitter attaches a comment to the end of the
// line before it, so a section's comment would follow the previous key's value. Here a section's
// comment is a line of its own above the section, at its indentation, and a value's comment
// follows the value. Scalars and flow lists still go through the emitter, which quotes what YAML
// needs.
std::string inline_yaml(const YAML::Node& value) {
  YAML::Node v = YAML::Clone(value);
  if (v.IsSequence()) v.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << v;
  std::string text = e.c_str();
  if (text.find('\n') != std::string::npos && v.IsScalar()) {
    YAML::Emitter q;
    q << YAML::DoubleQuoted << v.Scalar();
    text = q.c_str();
  }
  return text;
}

}  // namespace

std::vector<std::string> short_key_names(const std::vector<std::string>& keys) {
  auto leaf = [](const std::string& k) { return k.substr(k.rfind('.') + 1); };
  std::vector<std::string> names;
  for (const std::string& k : keys) {
    const auto same = std::count_if(keys.begin(), keys.end(), [&](const std::string& o) { return leaf(o) == leaf(k); });
    names.push_back(same > 1 ? k : leaf(k));
  }
  return names;
}

std::string file_safe(const std::string& text) {
  std::string out;
  for (char c : text)
    out += std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == '+' || c == '_' ? c : '_';
  return out;
}

std::optional<std::string> value_text(const std::string& text, const std::string& key, const std::string& source) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(cat(source, ": the configuration is not YAML: ", e.msg));
  }
  for (const std::string& part : split(key, '.')) {
    if (!node.IsMap()) return std::nullopt;
    YAML::Node next = node[part];
    if (!next.IsDefined()) return std::nullopt;
    node.reset(next);
  }
  if (node.IsScalar()) return node.Scalar();
  YAML::Node v = YAML::Clone(node);
  v.SetStyle(YAML::EmitterStyle::Flow);
  YAML::Emitter e;
  e << v;
  return std::string(e.c_str());
}

namespace {

std::string key_yaml(const std::string& key) {
  YAML::Emitter e;
  e << key;
  return e.c_str();
}

void write_map(std::vector<std::string>& lines, const ResolvedNode& n, int indent, bool comments);

// `n` as the value after "KEY:" (or after "- "): the rest of the line and any lines below.
void write_value(std::vector<std::string>& lines, std::string head, const ResolvedNode& n, int indent,
                 bool comments) {
  switch (n.kind) {
    case ResolvedNode::Kind::kValue:
      lines.push_back(cat(head, " ", inline_yaml(n.value),
                          comments && !n.comment.empty() ? "  # " + n.comment : std::string()));
      return;
    case ResolvedNode::Kind::kEmpty:
      lines.push_back(head + " ~");
      return;
    case ResolvedNode::Kind::kMap:
      if (n.children.empty()) {
        lines.push_back(head + " {}");
        return;
      }
      lines.push_back(head);
      write_map(lines, n, indent + 2, comments);
      return;
    case ResolvedNode::Kind::kList:
      if (n.items.empty()) {
        lines.push_back(head + " []");
        return;
      }
      lines.push_back(head);
      for (const auto& item : n.items) {
        const std::string dash = std::string(indent + 2, ' ') + "-";
        if (item->kind != ResolvedNode::Kind::kMap || item->children.empty()) {
          write_value(lines, dash, *item, indent + 2, comments);
          continue;
        }
        // A map item: its first key on the dash's line ("- shape: ball"), the rest below it;
        // comment lines that would come first go above the dash.
        std::vector<std::string> body;
        write_map(body, *item, indent + 4, comments);
        size_t first = 0;
        while (first < body.size() && body[first].find_first_not_of(' ') != std::string::npos &&
               body[first][body[first].find_first_not_of(' ')] == '#')
          ++first;
        for (size_t i = 0; i < body.size(); ++i)
          lines.push_back(i == first ? dash + " " + body[i].substr(indent + 4) : body[i]);
      }
      return;
  }
}

void write_map(std::vector<std::string>& lines, const ResolvedNode& n, int indent, bool comments) {
  const std::string pad(indent, ' ');
  for (const auto& [key, child] : n.children) {
    const bool section = child->kind == ResolvedNode::Kind::kMap || child->kind == ResolvedNode::Kind::kList;
    if (comments && section && !child->comment.empty()) lines.push_back(pad + "# " + child->comment);
    write_value(lines, pad + key_yaml(key) + ":", *child, indent, comments);
  }
}

}  // namespace

std::string Document::resolved_yaml(bool with_comments) const {
  if (resolved_->children.empty()) return "{}\n";
  std::vector<std::string> lines;
  write_map(lines, *resolved_, 0, with_comments);
  return join(lines, "\n") + "\n";
}

// ---------------------------------------------------------------------------------- Section

Section::Section(Document* doc, std::string path, YAML::Node user, ResolvedNode* resolved)
    : doc_(doc), path_(std::move(path)), resolved_(resolved) {
  user_.reset(user);
  doc_->declared_[path_];  // a visited map: its keys are checked even if none is read
}

std::string Section::child_path(const std::string& key) const { return join_path(path_, key); }

bool Section::lookup(const std::string& key, YAML::Node& out) const {
  if (!user_.IsMap()) return false;
  for (auto it = user_.begin(); it != user_.end(); ++it) {
    if (it->first.Scalar() == key) {
      out.reset(it->second);
      return true;
    }
  }
  return false;
}

bool Section::has(const std::string& key) const {
  YAML::Node n;
  return lookup(key, n);
}
bool Section::is_map(const std::string& key) const {
  YAML::Node n;
  return lookup(key, n) && n.IsMap();
}
bool Section::is_list(const std::string& key) const {
  YAML::Node n;
  return lookup(key, n) && n.IsSequence();
}
bool Section::is_scalar(const std::string& key) const {
  YAML::Node n;
  return lookup(key, n) && n.IsScalar();
}

void Section::declare(const std::string& key) {
  auto& d = doc_->declared_[path_];
  if (std::find(d.begin(), d.end(), key) == d.end()) d.push_back(key);
}

void Section::record(const std::string& key, const YAML::Node& value, const Spec& spec) {
  ResolvedNode* r = resolved_->child(key);
  r->kind = ResolvedNode::Kind::kValue;
  r->value = value;
  r->comment = spec_comment(spec);
}

Origin Section::origin(const std::string& key) const {
  const std::string p = key.empty() ? path_ : child_path(key);
  Origin o = doc_->value_origin(p);
  if (o.source.empty()) o = doc_->key_origin(p);
  return o;
}

void Section::fail(const std::string& key, const std::string& message) const {
  const std::string p = key.empty() ? path_ : child_path(key);
  const Origin o = origin(key);
  if (o.source.empty()) throw ConfigError(cat(p, ": ", message));
  throw ConfigError(cat(p, " (", o.describe(), "): ", message));
}

void Section::skip(const std::string& key) {
  declare(key);
  // Not in declared_ as a map path: check_unused_in() does not look inside.
  doc_->declared_.erase(child_path(key));
}

void Section::require(const std::string& key) const {
  if (!has(key)) {
    if (path_.empty()) throw ConfigError(cat("required setting '", key, "' is missing"));
    throw ConfigError(cat("required setting '", child_path(key), "' is missing (section '", path_,
                          "'", origin().source.empty() ? "" : cat(", ", origin().describe()), ")"));
  }
}

void Section::check_range(const std::string& key, double v, const Spec& spec) const {
  if (!spec.range.contains(v)) fail(key, out_of_range(v, spec));
}

double Section::parse_number(const std::string& key, const YAML::Node& node, const Spec& spec,
                             const std::string& where) const {
  double v = 0;
  if (!node.IsScalar() || !parse_double_text(node.Scalar(), v))
    fail(key, cat("expected a number", spec.unit.empty() ? "" : " in " + spec.unit, where,
                  ", got ", node_kind(node)));
  return v;
}

void Section::read(const std::string& key, double& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    const double v = parse_number(key, n, spec, "");
    check_range(key, v, spec);
    value = v;
  }
  record(key, YAML::Node(format_number(value)), spec);
}

void Section::read(const std::string& key, long& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    double v = 0;
    if (!n.IsScalar() || !parse_double_text(n.Scalar(), v) || std::floor(v) != v ||
        std::fabs(v) > 9.0e15)
      fail(key, cat("expected a whole number, got ", node_kind(n)));
    check_range(key, v, spec);
    value = static_cast<long>(v);
  }
  record(key, YAML::Node(std::to_string(value)), spec);
}

void Section::read(const std::string& key, int& value, const Spec& spec) {
  long v = value;
  Spec s = spec;
  if (s.range.unbounded())
    s.range = Range::closed(std::numeric_limits<int>::min(), std::numeric_limits<int>::max());
  read(key, v, s);
  value = static_cast<int>(v);
  resolved_->child(key)->comment = spec_comment(spec);
}

void Section::read(const std::string& key, bool& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    std::string t = n.IsScalar() ? n.Scalar() : "";
    std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
    if (t == "true" || t == "yes" || t == "on")
      value = true;
    else if (t == "false" || t == "no" || t == "off")
      value = false;
    else
      fail(key, cat("expected true or false, got ", node_kind(n)));
  }
  record(key, YAML::Node(value ? "true" : "false"), spec);
}

void Section::read(const std::string& key, std::string& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (!n.IsScalar()) fail(key, cat("expected a text value, got ", node_kind(n)));
    value = n.Scalar();
  }
  record(key, YAML::Node(value), spec);
}

void Section::read_fixed(const std::string& key, std::vector<double>& value, size_t count,
                         const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (!n.IsSequence() || (count && n.size() != count))
      fail(key, cat("expected a list of ", count ? std::to_string(count) + " " : std::string(),
                    "numbers like [", count == 4 ? "1, 0, 0, 0" : "0, 0, 1", "], got ",
                    n.IsSequence() ? cat("a list of ", n.size()) : node_kind(n)));
    std::vector<double> v;
    for (size_t i = 0; i < n.size(); ++i) {
      const double x = parse_number(key, n[i], spec, cat(" at item ", i));
      check_range(key, x, spec);
      v.push_back(x);
    }
    value = v;
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  for (double x : value) seq.push_back(format_number(x));
  record(key, seq, spec);
}

void Section::read(const std::string& key, std::vector<double>& value, const Spec& spec) {
  read_fixed(key, value, 0, spec);
}

void Section::read(const std::string& key, std::vector<int>& value, const Spec& spec) {
  std::vector<double> v(value.begin(), value.end());
  read_fixed(key, v, 0, spec);
  for (size_t i = 0; i < v.size(); ++i) {
    if (std::floor(v[i]) != v[i] || std::fabs(v[i]) > 2.0e9)
      fail(key, cat("expected whole numbers, item ", i, " is ", format_number(v[i])));
  }
  value.assign(v.begin(), v.end());
  YAML::Node seq(YAML::NodeType::Sequence);
  for (int x : value) seq.push_back(std::to_string(x));
  record(key, seq, spec);
}

void Section::read(const std::string& key, std::vector<std::string>& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (!n.IsSequence()) fail(key, cat("expected a list of names, got ", node_kind(n)));
    std::vector<std::string> v;
    for (size_t i = 0; i < n.size(); ++i) {
      if (!n[i].IsScalar()) fail(key, cat("item ", i, " is ", node_kind(n[i]), ", expected a name"));
      v.push_back(n[i].Scalar());
    }
    value = v;
  }
  YAML::Node seq(YAML::NodeType::Sequence);
  for (const auto& x : value) seq.push_back(x);
  record(key, seq, spec);
}

void Section::read_choice(const std::string& key, std::string& value,
                          const std::vector<std::string>& choices, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (!n.IsScalar()) fail(key, cat("expected one of ", join(choices), ", got ", node_kind(n)));
    const std::string v = n.Scalar();
    if (std::find(choices.begin(), choices.end(), v) == choices.end())
      fail(key, cat("'", v, "' is not one of: ", join(choices), did_you_mean(v, choices)));
    value = v;
  }
  record(key, YAML::Node(value), spec);
  resolved_->child(key)->comment = spec_comment(spec, "one of: " + join(choices));
}

void Section::read_auto(const std::string& key, std::optional<double>& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (n.IsScalar() && trim(n.Scalar()) == "auto") {
      value.reset();
    } else {
      double v = 0;
      if (!n.IsScalar() || !parse_double_text(n.Scalar(), v))
        fail(key, cat("expected 'auto' or a number", spec.unit.empty() ? "" : " in " + spec.unit,
                      ", got ", node_kind(n)));
      check_range(key, v, spec);
      value = v;
    }
  }
  record(key, YAML::Node(value ? format_number(*value) : std::string("auto")), spec);
  resolved_->child(key)->comment = spec_comment(spec, "or auto");
}

void Section::read_auto(const std::string& key, std::optional<int>& value, const Spec& spec) {
  std::optional<double> v;
  if (value) v = *value;
  read_auto(key, v, spec);
  if (!v) {
    value.reset();
    return;
  }
  if (std::floor(*v) != *v || std::fabs(*v) > std::numeric_limits<int>::max())
    fail(key, cat("expected 'auto' or a whole number, got ", format_number(*v)));
  value = static_cast<int>(*v);
}

void Section::read_path(const std::string& key, std::string& value, const Spec& spec) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n)) {
    if (!n.IsScalar()) fail(key, cat("expected a file path, got ", node_kind(n)));
    fs::path p = n.Scalar();  // "" (as --print-config writes an unset path): none
    const Origin o = origin(key);
    if (!p.empty() && p.is_relative() && o.from_file) p = fs::path(o.source).parent_path() / p;
    value = p.lexically_normal().string();
  }
  record(key, YAML::Node(value), spec);
}

Section Section::section(const std::string& key, const std::string& doc) {
  declare(key);
  YAML::Node n;
  if (lookup(key, n) && !n.IsMap() && !n.IsNull())
    fail(key, cat("expected a map of settings, got ", node_kind(n)));
  ResolvedNode* r = resolved_->child(key);
  r->kind = ResolvedNode::Kind::kMap;
  if (!doc.empty()) r->comment = doc;
  return Section(doc_, child_path(key), n, r);
}

std::vector<std::string> Section::user_keys() const {
  std::vector<std::string> keys;
  if (user_.IsMap())
    for (auto it = user_.begin(); it != user_.end(); ++it) keys.push_back(it->first.Scalar());
  return keys;
}

size_t Section::list_size(const std::string& key) {
  declare(key);
  YAML::Node n;
  const bool present = lookup(key, n);
  ResolvedNode* r = resolved_->child(key);
  r->kind = ResolvedNode::Kind::kList;
  if (!present || n.IsNull()) return 0;
  if (!n.IsSequence()) fail(key, cat("expected a list, got ", node_kind(n)));
  return n.size();
}

Section Section::list_item(const std::string& key, size_t index) {
  YAML::Node n;
  if (!lookup(key, n) || !n.IsSequence() || index >= n.size()) fail(key, cat("has no item ", index));
  YAML::Node item = n[index];
  const std::string p = cat(child_path(key), "[", index, "]");
  if (!item.IsMap()) {
    const Origin o = doc_->value_origin(p);
    throw ConfigError(cat(p, " (", o.describe(), "): expected a map of settings, got ", node_kind(item)));
  }
  ResolvedNode* r = resolved_->child(key);
  r->kind = ResolvedNode::Kind::kList;
  while (r->items.size() <= index) {
    r->items.push_back(std::make_unique<ResolvedNode>());
    r->items.back()->kind = ResolvedNode::Kind::kMap;
  }
  return Section(doc_, p, item, r->items[index].get());
}

}  // namespace idem::config
