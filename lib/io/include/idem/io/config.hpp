// The YAML configuration layer (docs/command-line.md, "Settings").
//
// A Document holds what the user gave (defaults are not in it: they live in each options
// struct, in-class) merged from `-c FILE` files and `--set a.b=value`
// assignments, and remembers where every key came from (file, line, column, or the --set that
// made it). Options structs read themselves through a Section: every read declares the key as
// valid, type-checks and range-checks the user's value, and records the resolved value (the
// user's or the default) with its unit and range for --print-config. After all reads,
// check_unused() reports every key that nobody read — a misspelt key — with its file and line
// and the closest valid spelling, as PBRT-v4's ParameterDictionary reports unused parameters.
#pragma once

#include <yaml-cpp/yaml.h>

#include <array>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace idem::config {

// A number as its shortest round-trip text: 0.45, 1e-06, 2000.
std::string format_number(double v);

// The value at the dotted `key` ("scene.material.friction"; no list indices) of the YAML `text`
// (a configuration as Document::resolved_yaml writes it, e.g. a file's `config` attribute), as
// one line of YAML: a scalar as written, a list or map in flow style ([0, 20]); nullopt when
// the key is absent. ConfigError when `text` is not YAML (`source` names it).
std::optional<std::string> value_text(const std::string& text, const std::string& key, const std::string& source);

// How dotted keys are named in labels and file names: each by its last component
// ("global_damping"), in full when another of `keys` shares that component.
std::vector<std::string> short_key_names(const std::vector<std::string>& keys);
// `text` for a file name: every character but a letter, a digit, . - + _ becomes _.
std::string file_safe(const std::string& text);

// Where a key or value came from.
struct Origin {
  std::string source;  // file path, or "--set a.b=v", or "" for a default
  int line = 0;        // 1-based; 0 when not from YAML text (a --set)
  int column = 0;      // 1-based
  bool from_file = false;  // source is a file path (relative paths in it are relative to its folder)
  // "run.yaml, line 4, column 3", "--set simulate.end_time=1", or "default".
  std::string describe() const;
};

// The allowed values of a number: an interval, open or closed at each end, possibly unbounded,
// and any single values allowed besides it (0 for "off", or a short list like 3 or 5).
class Range {
 public:
  static Range any() { return {}; }
  static Range positive() { return greater_than(0.0); }
  static Range non_negative() { return at_least(0.0); }
  static Range greater_than(double lo);
  static Range at_least(double lo);
  static Range at_most(double hi);
  static Range less_than(double hi);
  static Range closed(double lo, double hi);   // [lo, hi]
  static Range open_closed(double lo, double hi);  // (lo, hi]
  // Only these values: Range::values({6, 26}).
  static Range values(std::vector<double> allowed);
  // This range and `v` besides: Range::closed(8, 1000).or_value(0).
  Range or_value(double v) const;
  bool contains(double v) const;
  bool unbounded() const { return interval_ && !has_lo_ && !has_hi_; }
  // "> 0", ">= 1", "in [0, 1]", "in (0, 1]", "6 or 26", "0 or in [8, 1000]", "any"
  std::string describe() const;

 private:
  bool has_lo_ = false, has_hi_ = false, lo_open_ = false, hi_open_ = false;
  double lo_ = 0, hi_ = 0;
  bool interval_ = true;        // false: only the values below
  std::vector<double> values_;  // allowed besides the interval
};

// What a key means: unit (SI), allowed range, one-line description.
struct Spec {
  std::string unit;
  Range range = Range::any();
  std::string doc;
  // The same quantity described for another key.
  Spec with_doc(std::string other) const {
    Spec s = *this;
    s.doc = std::move(other);
    return s;
  }
};

// The words for a value outside its spec's range, as a bad YAML value and a bad value set in code
// (options.hpp) both report it: "value 9 is out of range; allowed: in [0, 5] voxels".
std::string out_of_range(double value, const Spec& spec);

class Section;
struct ResolvedNode;

class Document {
 public:
  Document();
  ~Document();
  Document(const Document&) = delete;
  Document& operator=(const Document&) = delete;

  // Merges a YAML file (maps merge recursively; scalars and lists replace). Throws IoError if
  // the file cannot be read, ConfigError on a YAML syntax error (with its line) or a duplicate key.
  void merge_file(const std::string& path);
  // Same for YAML text; `source` names it in messages.
  void merge_text(const std::string& text, const std::string& source);
  // Applies "a.b.c=value" (value parsed as YAML, so lists like [1, 2, 3] work; list items are
  // addressed as name[i]). `source` names it in messages (defaults to "--set ASSIGNMENT").
  void apply_set(const std::string& assignment, const std::string& source = "");

  // The root section; reads through it declare the valid keys.
  Section root();
  // Top-level sections that belong to other tools (a shared project config): known, not checked here.
  void allow_foreign_sections(const std::vector<std::string>& names);

  // Throws ConfigError listing every key in the user input that no read declared, each with its
  // origin and a suggestion. Call after all options have been read.
  void check_unused() const;

  // The resolved configuration (every value read, user's or default) as YAML, with comments
  // giving units and allowed ranges. Parsing it back gives the same configuration.
  std::string resolved_yaml(bool with_comments = true) const;

  // Files merged so far, in order.
  const std::vector<std::string>& files() const { return files_; }

 private:
  friend class Section;
  void record_origins(const YAML::Node& node, const std::string& path, const std::string& source,
                      bool from_file, bool with_lines);
  void check_unused_in(const YAML::Node& node, const std::string& path,
                       std::vector<std::string>& problems) const;
  Origin key_origin(const std::string& path) const;
  Origin value_origin(const std::string& path) const;

  YAML::Node user_;
  std::map<std::string, Origin> key_origins_;
  std::map<std::string, Origin> value_origins_;
  std::map<std::string, std::vector<std::string>> declared_;  // map path -> valid child keys
  std::set<std::string> foreign_;                             // top-level keys not checked
  std::unique_ptr<ResolvedNode> resolved_;
  std::vector<std::string> files_;
};

// A view of one map in the configuration, at a dotted path.
class Section {
 public:
  const std::string& path() const { return path_; }
  // The dotted path of a child key ("simulate.end_time").
  std::string child_path(const std::string& key) const;

  // True when the user gave `key` here.
  bool has(const std::string& key) const;
  bool is_map(const std::string& key) const;
  bool is_list(const std::string& key) const;
  bool is_scalar(const std::string& key) const;

  // Reads `key` into `value` if the user gave it (checking type and range), leaving the default
  // otherwise; either way the key is declared valid and its value recorded for --print-config.
  void read(const std::string& key, double& value, const Spec& spec = {});
  void read(const std::string& key, int& value, const Spec& spec = {});
  void read(const std::string& key, long& value, const Spec& spec = {});
  void read(const std::string& key, bool& value, const Spec& spec = {});
  void read(const std::string& key, std::string& value, const Spec& spec = {});
  void read(const std::string& key, std::vector<double>& value, const Spec& spec = {});
  void read(const std::string& key, std::vector<int>& value, const Spec& spec = {});
  void read(const std::string& key, std::vector<std::string>& value, const Spec& spec = {});
  template <size_t N>
  void read(const std::string& key, std::array<double, N>& value, const Spec& spec = {}) {
    std::vector<double> v(value.begin(), value.end());
    read_fixed(key, v, N, spec);
    for (size_t i = 0; i < N; ++i) value[i] = v[i];
  }
  template <size_t N>
  void read(const std::string& key, std::array<int, N>& value, const Spec& spec = {}) {
    std::vector<double> v(value.begin(), value.end());
    read_fixed(key, v, N, spec);
    for (size_t i = 0; i < N; ++i) {
      if (v[i] != static_cast<double>(static_cast<int>(v[i])))
        fail(key, "expected whole numbers, item " + std::to_string(i) + " is " + format_number(v[i]));
      value[i] = static_cast<int>(v[i]);
    }
  }
  // A string from a fixed list; a wrong value names the allowed ones and the closest.
  void read_choice(const std::string& key, std::string& value,
                   const std::vector<std::string>& choices, const Spec& spec = {});
  // A number or the word "auto" (nullopt).
  void read_auto(const std::string& key, std::optional<double>& value, const Spec& spec = {});
  void read_auto(const std::string& key, std::optional<int>& value, const Spec& spec = {});
  // A file path; a relative path given in a config file is taken relative to that file's folder;
  // "" is no path.
  void read_path(const std::string& key, std::string& value, const Spec& spec = {});
  // Declares `key` valid without checking what is inside (a section read by another stage).
  void skip(const std::string& key);
  // Declares `key` as required: a ConfigError if the user did not give it.
  void require(const std::string& key) const;

  // A nested map (created empty if absent). Declares `key`.
  Section section(const std::string& key, const std::string& doc = "");
  // Keys the user gave in this map, in file order, for maps whose keys are names (scene.shapes).
  std::vector<std::string> user_keys() const;
  // A list of maps: its length and its items (paths like scene.grains[3]). Declares `key`.
  size_t list_size(const std::string& key);
  Section list_item(const std::string& key, size_t index);

  // Where the user's `key` (or this section, for key "") came from.
  Origin origin(const std::string& key = "") const;
  // Throws ConfigError("<path> (<origin>): <message>").
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  friend class Document;
  Section(Document* doc, std::string path, YAML::Node user, ResolvedNode* resolved);
  // The user's value for `key` in this map, if given.
  bool lookup(const std::string& key, YAML::Node& out) const;
  void declare(const std::string& key);
  void record(const std::string& key, const YAML::Node& value, const Spec& spec);
  void read_fixed(const std::string& key, std::vector<double>& value, size_t n, const Spec& spec);
  double parse_number(const std::string& key, const YAML::Node& node, const Spec& spec,
                      const std::string& where) const;
  void check_range(const std::string& key, double v, const Spec& spec) const;

  Document* doc_;
  std::string path_;
  YAML::Node user_;  // a map, or null when the user gave nothing here
  ResolvedNode* resolved_;
};

}  // namespace idem::config
