// Options declared once: an options struct lists its keys in one table, and both reading the
// YAML and checking a struct filled in code are done from that table.
//
//   const config::OptionTable<Knobs>& Knobs::options() {
//     static const config::OptionTable<Knobs> table{
//         {
//             {"gain", &Knobs::gain, {"", Range::closed(0, 1), "fraction of the signal kept"}},
//             {"limit", &Knobs::limit, {"", Range::positive(), "stop above this"}},
//             config::choice("mode", &Knobs::mode, mode_choices(), {"", {}, "how it is applied"}),
//         },
//         {{"gain", [](const Knobs& k) {
//             return k.gain <= k.limit ? "" : cat(k.gain, " exceeds limit ", k.limit); }}},
//     };
//     return table;
//   }
//   void Knobs::read(config::Section& root) { Section s = root.section("knobs"); options().read(s, *this); }
//   void Knobs::check() const { options().check(*this, "knobs"); }
//
// An entry (Option) is a key, where its value lives in the struct (a member, or a member of a
// member struct), and its Spec (unit, range, doc). Reading an entry is Section::read: the key is
// declared, its type and range checked, its value recorded for --print-config. Checking an entry
// tests the member against the same range and throws ConfigError "knobs.gain: value 2 is out of
// range; allowed: in [0, 1]", the words a bad YAML value gets, without the file and line.
// Member types: double, int, long, bool, std::string, std::vector of double, int or
// std::string, std::array of double or int, std::optional<double> and std::optional<int> (a
// number or "auto", nullopt). Made by functions: path() (a file path, relative to the config
// file that gives it), choice() (an enum, or a std::string, from a Choices name table), and
// section() (a nested map read by its own table, or by more entries of the same struct).
// Anything else is an Option built from a reader and a checker (the custom constructor).
//
// A rule (Rule) is a condition across keys, declared once with the key it is reported at. read()
// applies the rules after all keys, failing with that key's file and line; check() applies the
// same rules with the same message.
//
// Choices is an enum's one name table {value, "name", doc}: parsing, the value's name in
// messages and output files, the list of names and what each means in --print-config.
#pragma once

#include <array>
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/config.hpp"

namespace idem::config {

// ------------------------------------------------------------------------------ Choices

// The names of an enum's values (or the allowed values of a text key, E = std::string), each
// with what it means. The order of the entries is the order of every list shown to the user.
template <class E>
class Choices {
 public:
  struct Entry {
    E value;
    std::string name;
    std::string doc;  // what it means; may be empty
  };
  Choices(std::initializer_list<Entry> entries) : entries_(entries) {}
  explicit Choices(std::vector<Entry> entries) : entries_(std::move(entries)) {}

  const std::vector<Entry>& entries() const { return entries_; }
  std::vector<std::string> names() const {
    std::vector<std::string> out;
    for (const auto& e : entries_) out.push_back(e.name);
    return out;
  }
  const Entry* find(const E& value) const {
    for (const auto& e : entries_)
      if (e.value == value) return &e;
    return nullptr;
  }
  const Entry* find_name(const std::string& name) const {
    for (const auto& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }
  // The name of `value` ("?" for a value the table lacks, which check() refuses).
  const std::string& name(const E& value) const {
    static const std::string unknown = "?";
    const Entry* e = find(value);
    return e ? e->name : unknown;
  }
  // Why `name` is not a name here, as a bad YAML value is told ("'x' is not one of: a, b; did
  // you mean 'a'?"); empty when it is one.
  std::string problem(const std::string& name) const {
    if (find_name(name)) return "";
    return cat("'", name, "' is not one of: ", join(names()), did_you_mean(name, names()));
  }
  // The value named `name`; ConfigError "<where>: <problem>" otherwise.
  E parse(const std::string& name, const std::string& where) const {
    if (const Entry* e = find_name(name)) return e->value;
    throw ConfigError(cat(where, ": ", problem(name)));
  }
  // "a: what a means; b: what b means" over the names that have a doc.
  std::string describe() const {
    std::vector<std::string> parts;
    for (const auto& e : entries_)
      if (!e.doc.empty()) parts.push_back(e.name + ": " + e.doc);
    return join(parts, "; ");
  }

 private:
  std::vector<Entry> entries_;
};

// The allowed values of a text key, each its own name: names({{"flag", "doc"}, {"drop", "doc"}}).
inline Choices<std::string> names(std::initializer_list<std::pair<std::string, std::string>> names_and_docs) {
  std::vector<Choices<std::string>::Entry> entries;
  for (const auto& [name, doc] : names_and_docs) entries.push_back({name, name, doc});
  return Choices<std::string>(std::move(entries));
}

// ------------------------------------------------------------------------------ fields

namespace detail {

// How a member of type M is read (Section::read and friends) and checked: problem() is empty
// for a usable value, else the words a bad YAML value gets.
template <class M, class = void>
struct Field;

template <class M>
struct Number {
  static void read(Section& s, const std::string& key, M& v, const Spec& spec) { s.read(key, v, spec); }
  static std::string problem(const M& v, const Spec& spec) {
    return spec.range.contains(static_cast<double>(v)) ? "" : out_of_range(static_cast<double>(v), spec);
  }
};
template <>
struct Field<double> : Number<double> {};
template <>
struct Field<int> : Number<int> {};
template <>
struct Field<long> : Number<long> {};

template <class M>
struct Plain {  // any value of the type is usable
  static void read(Section& s, const std::string& key, M& v, const Spec& spec) { s.read(key, v, spec); }
  static std::string problem(const M&, const Spec&) { return ""; }
};
template <>
struct Field<bool> : Plain<bool> {};
template <>
struct Field<std::string> : Plain<std::string> {};

template <class C>
struct Items {  // every item in the range
  static void read(Section& s, const std::string& key, C& v, const Spec& spec) { s.read(key, v, spec); }
  static std::string problem(const C& v, const Spec& spec) {
    for (const auto& x : v)
      if (std::string p = Field<std::decay_t<decltype(x)>>::problem(x, spec); !p.empty()) return p;
    return "";
  }
};
template <class X>
struct Field<std::vector<X>> : Items<std::vector<X>> {};
template <class X, std::size_t N>
struct Field<std::array<X, N>> : Items<std::array<X, N>> {};

template <class X>
struct Field<std::optional<X>> {  // a number or "auto"
  static void read(Section& s, const std::string& key, std::optional<X>& v, const Spec& spec) {
    s.read_auto(key, v, spec);
  }
  static std::string problem(const std::optional<X>& v, const Spec& spec) {
    return v ? Field<X>::problem(*v, spec) : "";
  }
};

}  // namespace detail

// ------------------------------------------------------------------------------ Option

template <class T>
class OptionTable;

// One key of an options struct T.
template <class T>
class Option {
 public:
  // Reads `key` from the section into the object (declaring it, checking it, recording it).
  using Reader = std::function<void(Section& section, const std::string& key, T& object)>;
  // Throws ConfigError "<path>: <why>" unless the object's value is usable; `path` is the key's
  // dotted path ("coupling.threshold").
  using Checker = std::function<void(const T& object, const std::string& path)>;

  // {key, &T::member, spec}: a member of one of the types listed at the top.
  template <class M>
  Option(std::string key, M T::*member, Spec spec = {})
      : Option(std::move(key), std::move(spec), [member](auto& t) -> auto& { return t.*member; }) {}
  // {key, &T::part, &Part::member, spec}: a member of a member struct (material.density).
  template <class P, class M>
  Option(std::string key, P T::*part, M P::*member, Spec spec = {})
      : Option(std::move(key), std::move(spec),
               [part, member](auto& t) -> auto& { return (t.*part).*member; }) {}
  // Any other kind of value: how to read it and how to check it.
  Option(std::string key, Spec spec, Reader read, Checker check)
      : key_(std::move(key)), spec_(std::move(spec)), read_(std::move(read)), check_(std::move(check)) {}

  // Read and checked only when `condition` holds for the values read so far (earlier keys):
  // otherwise the key is not valid here (a misspelt key is reported for it) and not checked.
  Option when(std::function<bool(const T&)> condition) const {
    Option o = *this;
    o.when_ = std::move(condition);
    return o;
  }
  // The user must give this key (when it applies).
  Option required() const {
    Option o = *this;
    o.required_ = true;
    return o;
  }

  const std::string& key() const { return key_; }
  const Spec& spec() const { return spec_; }
  bool applies(const T& object) const { return !when_ || when_(object); }
  void read(Section& section, T& object) const {
    if (required_) section.require(key_);
    read_(section, key_, object);
  }
  void check(const T& object, const std::string& path) const { check_(object, path); }

 private:
  // A member reached by get(object): read and checked as detail::Field<its type>.
  template <class Get>
  Option(std::string key, Spec spec, Get get) : key_(std::move(key)), spec_(std::move(spec)) {
    using M = std::remove_reference_t<decltype(get(std::declval<T&>()))>;
    read_ = [get, spec = spec_](Section& s, const std::string& k, T& t) { detail::Field<M>::read(s, k, get(t), spec); };
    check_ = [get, spec = spec_](const T& t, const std::string& path) {
      if (std::string p = detail::Field<M>::problem(get(t), spec); !p.empty()) throw ConfigError(cat(path, ": ", p));
    };
  }

  std::string key_;
  Spec spec_;
  Reader read_;
  Checker check_;
  std::function<bool(const T&)> when_;
  bool required_ = false;
};

namespace detail {
template <class E>
Spec with_names(Spec spec, const Choices<E>& choices) {
  const std::string what = choices.describe();
  if (!what.empty()) spec.doc = spec.doc.empty() ? what : spec.doc + "; " + what;
  return spec;
}
}  // namespace detail

// A file path: a relative path given in a config file is taken relative to that file's folder.
template <class T>
Option<T> path(std::string key, std::string T::*member, Spec spec = {}) {
  return Option<T>(std::move(key), spec,
                   [member, spec](Section& s, const std::string& k, T& t) { s.read_path(k, t.*member, spec); },
                   [](const T&, const std::string&) {});
}

// One of the names of `choices`, stored as the value (an enum) or as the name (E = std::string).
// Messages, --print-config and the file's value all use the table's names.
template <class T, class Get, class E>
Option<T> choice_at(std::string key, Get get, const Choices<E>& choices, Spec spec) {
  return Option<T>(
      std::move(key), spec,
      [get, choices, spec = detail::with_names(spec, choices)](Section& s, const std::string& k, T& t) {
        std::string name = choices.name(get(t));
        s.read_choice(k, name, choices.names(), spec);
        if (const auto* e = choices.find_name(name)) get(t) = e->value;
      },
      [get, choices](const T& t, const std::string& path) {
        if (choices.find(get(t))) return;
        if constexpr (std::is_same_v<E, std::string>)
          throw ConfigError(cat(path, ": ", choices.problem(get(t))));
        else
          throw ConfigError(cat(path, ": value ", static_cast<long>(get(t)), " is not one of: ", join(choices.names())));
      });
}
template <class T, class E>
Option<T> choice(std::string key, E T::*member, const Choices<E>& choices, Spec spec = {}) {
  return choice_at<T>(std::move(key), [member](auto& t) -> auto& { return t.*member; }, choices, std::move(spec));
}
template <class T, class P, class E>
Option<T> choice(std::string key, P T::*part, E P::*member, const Choices<E>& choices, Spec spec = {}) {
  return choice_at<T>(std::move(key), [part, member](auto& t) -> auto& { return (t.*part).*member; }, choices,
                      std::move(spec));
}

// A nested map `key` read by `table` into the member struct (coupling.solid_fraction), or, with
// no member, into more of this struct's own members (scene.fluid.box). `table` is a static
// (an options() function's): it must outlive this entry.
template <class T, class P>
Option<T> section(std::string key, P T::*member, const OptionTable<P>& table, std::string doc = "") {
  const OptionTable<P>* t = &table;
  return Option<T>(
      std::move(key), {"", {}, doc},
      [t, member, doc](Section& s, const std::string& k, T& object) {
        Section sub = s.section(k, doc);
        t->read(sub, object.*member);
      },
      [t, member](const T& object, const std::string& path) { t->check(object.*member, path); });
}
template <class T>
Option<T> section(std::string key, const OptionTable<T>& table, std::string doc = "") {
  const OptionTable<T>* t = &table;
  return Option<T>(
      std::move(key), {"", {}, doc},
      [t, doc](Section& s, const std::string& k, T& object) {
        Section sub = s.section(k, doc);
        t->read(sub, object);
      },
      [t](const T& object, const std::string& path) { t->check(object, path); });
}

// ------------------------------------------------------------------------------ Rule

// A broken rule: the key it is reported at (relative to the table's section: "grain_courant",
// "grains[2].shape") and why.
struct Problem {
  std::string key;
  std::string message;  // empty: the rule holds
};

// A condition across keys of T, declared once.
template <class T>
class Rule {
 public:
  // Reported at `key`; `broken` returns "" when the rule holds, else why not.
  Rule(std::string key, std::function<std::string(const T&)> broken)
      : find_([key = std::move(key), broken = std::move(broken)](const T& t) { return Problem{key, broken(t)}; }) {}
  // A rule whose key depends on the values (the first of several consistency conditions).
  explicit Rule(std::function<Problem(const T&)> find) : find_(std::move(find)) {}

  Problem operator()(const T& object) const { return find_(object); }

 private:
  std::function<Problem(const T&)> find_;
};

// ------------------------------------------------------------------------------ OptionTable

// The keys of one options struct and the rules between them.
template <class T>
class OptionTable {
 public:
  OptionTable(std::initializer_list<Option<T>> options, std::initializer_list<Rule<T>> rules = {})
      : options_(options), rules_(rules) {}
  OptionTable(std::vector<Option<T>> options, std::vector<Rule<T>> rules)
      : options_(std::move(options)), rules_(std::move(rules)) {}

  // Reads every key that applies from `section` in table order, then applies the rules
  // (ConfigError at the rule's key, with its file and line).
  void read(Section& section, T& object) const {
    read_keys(section, object);
    apply_rules(section, object);
  }
  // The two halves of read(), for a struct whose rules hold only once it is complete.
  void read_keys(Section& section, T& object) const {
    for (const auto& o : options_)
      if (o.applies(object)) o.read(section, object);
  }
  void apply_rules(const Section& section, const T& object) const {
    for (const auto& r : rules_)
      if (Problem p = r(object); !p.message.empty()) section.fail(p.key, p.message);
  }

  // ConfigError "<path>.<key>: <why>" for the first value outside its range, name not in its
  // table, or rule broken. `path` names the section ("coupling", "scene.fluid").
  void check(const T& object, const std::string& path) const {
    for (const auto& o : options_)
      if (o.applies(object)) o.check(object, join_key(path, o.key()));
    for (const auto& r : rules_)
      if (Problem p = r(object); !p.message.empty()) throw ConfigError(cat(join_key(path, p.key), ": ", p.message));
  }

  // The spec of `key`, for another table that declares the same quantity under its own key
  // (std::logic_error when there is no such key: a programming error).
  const Spec& spec(const std::string& key) const {
    for (const auto& o : options_)
      if (o.key() == key) return o.spec();
    throw std::logic_error("no option '" + key + "' in this table");
  }

 private:
  static std::string join_key(const std::string& path, const std::string& key) {
    if (path.empty()) return key;
    if (key.empty()) return path;
    return path + "." + key;
  }
  std::vector<Option<T>> options_;
  std::vector<Rule<T>> rules_;
};

}  // namespace idem::config
