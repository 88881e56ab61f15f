// Options declared once (options.hpp): a bad value is refused in the same words whether it came
// from YAML or was set in code; a choice's one name table reads, names and prints; a rule across
// keys is declared once and applied by both read() and check().
#include <gtest/gtest.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/options.hpp"

using namespace idem;
using config::Option;
using config::OptionTable;
using config::Range;
using config::Section;

namespace {

enum class Mode { kFast, kExact, kOff };

const config::Choices<Mode>& modes() {
  static const config::Choices<Mode> c{
      {Mode::kFast, "fast", "one pass"}, {Mode::kExact, "exact", "until converged"}, {Mode::kOff, "off", ""}};
  return c;
}

struct Inner {
  int passes = 2;
  bool verbose = false;
};

struct Knobs {
  double gain = 0.5;
  double limit = 1.0;
  int count = 3;
  std::optional<double> step;         // auto
  std::optional<int> substeps;        // auto
  std::array<double, 3> axis{0, 0, 1};
  std::vector<int> members;
  Mode mode = Mode::kFast;
  std::string planner = "estimate";
  std::string file;
  double tolerance = 1e-6;            // only with mode: exact
  Inner inner;

  static const OptionTable<Inner>& inner_options() {
    static const OptionTable<Inner> t{{
        {"passes", &Inner::passes, {"", Range::closed(1, 10), "passes per step"}},
        {"verbose", &Inner::verbose, {"", {}, "say more"}},
    }};
    return t;
  }
  static const OptionTable<Knobs>& options() {
    static const OptionTable<Knobs> t{
        {
            {"gain", &Knobs::gain, {"", Range::closed(0, 1), "fraction kept"}},
            {"limit", &Knobs::limit, {"", Range::positive(), "stop above this"}},
            {"count", &Knobs::count, {"", Range::values({3, 5}), "window"}},
            {"step", &Knobs::step, {"s", Range::positive(), "time step"}},
            {"substeps", &Knobs::substeps, {"", Range::closed(1, 100), "sub-steps"}},
            {"axis", &Knobs::axis, {"", Range::closed(-1, 1), "direction"}},
            {"members", &Knobs::members, {"", Range::at_least(1), "members"}},
            config::choice("mode", &Knobs::mode, modes(), {"", {}, "how it runs"}),
            config::choice("planner", &Knobs::planner, config::names({{"estimate", ""}, {"measure", "timed"}})),
            config::path("file", &Knobs::file, {"", {}, "input"}),
            Option<Knobs>{"tolerance", &Knobs::tolerance, {"", Range::positive(), "residual"}}.when(
                [](const Knobs& k) { return k.mode == Mode::kExact; }),
            config::section("inner", &Knobs::inner, inner_options(), "the inner loop"),
        },
        {
            {"gain", [](const Knobs& k) -> std::string {
               if (k.gain <= k.limit) return "";
               return cat(k.gain, " exceeds limit ", k.limit);
             }},
        }};
    return t;
  }
  void read(Section& root) {
    Section s = root.section("knobs", "the knobs");
    options().read(s, *this);
  }
  void check() const { options().check(*this, "knobs"); }
};

Knobs load(const std::string& text, std::string* printed = nullptr) {
  config::Document doc;
  doc.merge_text(text, "run.yaml");
  Knobs k;
  Section root = doc.root();
  k.read(root);
  doc.check_unused();
  if (printed) *printed = doc.resolved_yaml();
  return k;
}

std::string read_error(const std::string& text) {
  try {
    load(text);
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

std::string check_error(const Knobs& k) {
  try {
    k.check();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "check() accepted the knobs";
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

}  // namespace

TEST(Options, ReadsEveryKindAndKeepsDefaults) {
  const Knobs d = load("");
  EXPECT_EQ(d.gain, 0.5);
  EXPECT_FALSE(d.step);
  EXPECT_EQ(d.mode, Mode::kFast);
  EXPECT_NO_THROW(d.check());
  const Knobs k = load(
      "knobs:\n  gain: 0.25\n  count: 5\n  step: 1e-3\n  substeps: 4\n  axis: [1, 0, 0]\n  members: [2, 3]\n"
      "  mode: exact\n  planner: measure\n  file: data/in.h5\n  tolerance: 1e-9\n  inner: {passes: 4}\n");
  EXPECT_EQ(k.gain, 0.25);
  EXPECT_EQ(k.count, 5);
  EXPECT_EQ(*k.step, 1e-3);
  EXPECT_EQ(*k.substeps, 4);
  EXPECT_EQ(k.axis[0], 1);
  EXPECT_EQ(k.members, (std::vector<int>{2, 3}));
  EXPECT_EQ(k.mode, Mode::kExact);
  EXPECT_EQ(k.planner, "measure");
  EXPECT_EQ(k.file, "data/in.h5");
  EXPECT_EQ(k.tolerance, 1e-9);
  EXPECT_EQ(k.inner.passes, 4);
  EXPECT_NO_THROW(k.check());
}

// The same words from a YAML value and from a value set in code; the YAML one adds where.
TEST(Options, ARangeIsRefusedFromYamlAndFromCheckInTheSameWords) {
  const std::string words = "value 2 is out of range; allowed: in [0, 1]";
  const std::string yaml = read_error("knobs:\n  gain: 2\n");
  EXPECT_HAS(yaml, "knobs.gain (run.yaml, line 2, column 9): " + words);
  Knobs k;
  k.gain = 2;
  EXPECT_EQ(check_error(k), "knobs.gain: " + words);

  EXPECT_HAS(read_error("knobs:\n  count: 4\n"), "knobs.count (run.yaml, line 2, column 10): value 4 is out of range; allowed: 3 or 5");
  k = Knobs{};
  k.count = 4;
  EXPECT_EQ(check_error(k), "knobs.count: value 4 is out of range; allowed: 3 or 5");
  // Every kind of number: an "auto" one, list items, a nested section's key.
  k = Knobs{};
  k.step = -1;
  EXPECT_EQ(check_error(k), "knobs.step: value -1 is out of range; allowed: > 0 s");
  k = Knobs{};
  k.substeps = 0;
  EXPECT_EQ(check_error(k), "knobs.substeps: value 0 is out of range; allowed: in [1, 100]");
  k = Knobs{};
  k.axis[2] = 3;
  EXPECT_EQ(check_error(k), "knobs.axis: value 3 is out of range; allowed: in [-1, 1]");
  k = Knobs{};
  k.inner.passes = 11;
  EXPECT_EQ(check_error(k), "knobs.inner.passes: value 11 is out of range; allowed: in [1, 10]");
  EXPECT_HAS(read_error("knobs:\n  inner: {passes: 11}\n"),
             "knobs.inner.passes (run.yaml, line 2, column 19): value 11 is out of range; allowed: in [1, 10]");
  EXPECT_HAS(read_error("knobs:\n  substeps: 2.5\n"), "expected 'auto' or a whole number");
}

// One table: the names read, the value's name, the list in messages, and --print-config.
TEST(Options, AChoiceTableRoundTrips) {
  for (const auto& e : modes().entries()) {
    EXPECT_EQ(modes().name(e.value), e.name);
    EXPECT_EQ(modes().parse(e.name, "knobs.mode"), e.value);
    Knobs k = load("knobs:\n  mode: " + e.name + "\n");
    EXPECT_EQ(k.mode, e.value);
  }
  EXPECT_EQ(modes().names(), (std::vector<std::string>{"fast", "exact", "off"}));
  const std::string e = read_error("knobs:\n  mode: exakt\n");
  EXPECT_HAS(e, "knobs.mode (run.yaml, line 2, column 9): 'exakt' is not one of: fast, exact, off; did you mean 'exact'?");
  try {
    modes().parse("exakt", "knobs.mode");
    ADD_FAILURE();
  } catch (const ConfigError& c) {
    EXPECT_EQ(std::string(c.what()), "knobs.mode: 'exakt' is not one of: fast, exact, off; did you mean 'exact'?");
  }
  // A value outside the table, set in code, and a text choice.
  Knobs k;
  k.mode = static_cast<Mode>(7);
  EXPECT_EQ(check_error(k), "knobs.mode: value 7 is not one of: fast, exact, off");
  EXPECT_EQ(modes().name(static_cast<Mode>(7)), "?");
  k = Knobs{};
  k.planner = "mesure";
  EXPECT_EQ(check_error(k), "knobs.planner: 'mesure' is not one of: estimate, measure; did you mean 'measure'?");

  std::string printed;
  load("knobs:\n  mode: off\n", &printed);
  EXPECT_HAS(printed, "  mode: off  # one of: fast, exact, off; how it runs; fast: one pass; exact: until converged\n");
  EXPECT_HAS(printed, "  planner: estimate  # one of: estimate, measure; measure: timed\n");
  config::Document again;
  again.merge_text(printed, "printed.yaml");
  Knobs p;
  Section root = again.root();
  p.read(root);
  again.check_unused();
  EXPECT_EQ(p.mode, Mode::kOff);
  EXPECT_EQ(again.resolved_yaml(), printed);
}

// The rule is declared once; read() reports it at its key with the file and line, check() in
// the same words.
TEST(Options, ACrossKeyRuleIsDeclaredOnceForReadAndCheck) {
  const std::string yaml = read_error("knobs:\n  limit: 0.3\n  gain: 0.4\n");
  EXPECT_EQ(yaml, "knobs.gain (run.yaml, line 3, column 9): 0.4 exceeds limit 0.3");
  Knobs k;
  k.gain = 0.4;
  k.limit = 0.3;
  EXPECT_EQ(check_error(k), "knobs.gain: 0.4 exceeds limit 0.3");
  // Reported at its key even when the user gave only the other one.
  EXPECT_EQ(read_error("knobs:\n  limit: 0.3\n  gain: 0.4\n").find("knobs.gain"), 0u);
  EXPECT_EQ(read_error("knobs:\n  limit: 0.1\n"), "knobs.gain: 0.5 exceeds limit 0.1");
}

TEST(Options, ConditionalKeysApplyOnlyWhenTheirConditionHolds) {
  // tolerance is a key only with mode: exact.
  EXPECT_HAS(read_error("knobs:\n  tolerance: 1e-9\n"), "unknown key 'knobs.tolerance'");
  EXPECT_NO_THROW(load("knobs:\n  mode: exact\n  tolerance: 1e-9\n"));
  Knobs k;
  k.tolerance = -1;  // not checked: mode is fast
  EXPECT_NO_THROW(k.check());
  k.mode = Mode::kExact;
  EXPECT_EQ(check_error(k), "knobs.tolerance: value -1 is out of range; allowed: > 0");
}

TEST(Options, RequiredKeysAndSharedSpecs) {
  struct Need {
    double x = 0;
  };
  const OptionTable<Need> t{{Option<Need>{"x", &Need::x, {"m", Range::positive(), "where"}}.required()}};
  config::Document doc;
  doc.merge_text("need: {}\n", "run.yaml");
  Section root = doc.root();
  Section s = root.section("need");
  Need n;
  try {
    t.read(s, n);
    ADD_FAILURE();
  } catch (const ConfigError& e) {
    EXPECT_HAS(std::string(e.what()), "required setting 'need.x' is missing");
  }
  EXPECT_EQ(t.spec("x").unit, "m");
  EXPECT_THROW(t.spec("y"), std::logic_error);
}

TEST(Options, RangeValuesAndOrValue) {
  const Range r = Range::closed(8, 1000).or_value(0);
  EXPECT_EQ(r.describe(), "0 or in [8, 1000]");
  EXPECT_TRUE(r.contains(0));
  EXPECT_FALSE(r.contains(4));
  EXPECT_TRUE(r.contains(8));
  EXPECT_EQ(Range::values({6, 26}).describe(), "6 or 26");
  EXPECT_FALSE(Range::values({6, 26}).contains(7));
  EXPECT_FALSE(Range::values({6, 26}).unbounded());
}
