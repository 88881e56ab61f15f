// The configuration layer: every error a user can make names the key, where it came from,
// what is allowed and, for a typo, the closest valid spelling.
#include <gtest/gtest.h>

#include <array>
#include <optional>

#include "idem/core/error.hpp"
#include "idem/io/config.hpp"

using namespace idem;
using idem::config::Range;

namespace {

struct Options {
  double end_time = 0.45;
  std::optional<double> time_step;
  int frames = 10;
  bool checkpoint = false;
  std::string law = "per_node";
  std::array<double, 3> gravity{0, 0, -9.81};
  std::vector<std::string> names;
  struct Grain {
    std::string shape;
    std::array<double, 3> position{0, 0, 0};
  };
  std::vector<Grain> grains;
  std::vector<std::pair<std::string, double>> shapes;

  void read(config::Section& root) {
    auto s = root.section("simulate");
    s.read("end_time", end_time, {"s", Range::positive(), "simulated time"});
    s.read_auto("time_step", time_step, {"s", Range::positive()});
    s.read("frames", frames, {"", Range::closed(1, 1000)});
    s.read("checkpoint", checkpoint);
    s.read_choice("contact_law", law, {"per_node", "traction"});
    auto scene = root.section("scene");
    scene.read("gravity", gravity, {"m/s^2"});
    scene.read("names", names);
    const size_t n = scene.list_size("grains");
    for (size_t i = 0; i < n; ++i) {
      auto g = scene.list_item("grains", i);
      Grain gr;
      g.require("shape");
      g.read("shape", gr.shape);
      g.read("position", gr.position, {"m"});
      grains.push_back(gr);
    }
    auto sh = scene.section("shapes");
    for (const auto& name : sh.user_keys()) {
      auto one = sh.section(name);
      double r = 1e-3;
      one.read("radius", r, {"m", Range::positive()});
      shapes.emplace_back(name, r);
    }
  }
};

// Loads `text` as the file "run.yaml" plus `sets`, reads Options, checks unused keys.
Options load(const std::string& text, const std::vector<std::string>& sets = {}) {
  config::Document doc;
  doc.merge_text(text, "run.yaml");
  for (const auto& s : sets) doc.apply_set(s);
  Options o;
  auto root = doc.root();
  o.read(root);
  doc.check_unused();
  return o;
}

std::string error_of(const std::string& text, const std::vector<std::string>& sets = {}) {
  try {
    load(text, sets);
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError for:\n" << text;
  return "";
}

#define EXPECT_HAS(text, part) EXPECT_NE((text).find(part), std::string::npos) << (text)

}  // namespace

TEST(Config, DefaultsFileValuesAndSetOverrides) {
  Options o = load("simulate:\n  end_time: 0.2\n  time_step: 1e-6\nscene:\n  gravity: [0, 0, -1]\n",
                   {"simulate.frames=20", "simulate.checkpoint=yes"});
  EXPECT_DOUBLE_EQ(o.end_time, 0.2);
  ASSERT_TRUE(o.time_step.has_value());
  EXPECT_DOUBLE_EQ(*o.time_step, 1e-6);
  EXPECT_EQ(o.frames, 20);
  EXPECT_TRUE(o.checkpoint);
  EXPECT_EQ(o.law, "per_node");
  EXPECT_DOUBLE_EQ(o.gravity[2], -1.0);
  Options d = load("");
  EXPECT_DOUBLE_EQ(d.end_time, 0.45);
  EXPECT_FALSE(d.time_step.has_value());
}

TEST(Config, MisspeltKeyNamesKeyFileLineAndSuggestion) {
  const std::string e = error_of("simulate:\n  end_time: 0.2\n  end_tmie: 0.3\n");
  EXPECT_HAS(e, "'simulate.end_tmie'");
  EXPECT_HAS(e, "run.yaml, line 3");
  EXPECT_HAS(e, "did you mean 'end_time'?");
}

TEST(Config, MisspeltSectionAndNestedListKeys) {
  EXPECT_HAS(error_of("simulte:\n  end_time: 1\n"), "did you mean 'simulate'?");
  const std::string e = error_of("scene:\n  grains:\n    - {shape: a}\n    - {shape: b, postion: [0, 0, 1]}\n");
  EXPECT_HAS(e, "'scene.grains[1].postion'");
  EXPECT_HAS(e, "line 4");
  EXPECT_HAS(e, "did you mean 'position'?");
  // Keys of user-named entries are checked too.
  EXPECT_HAS(error_of("scene:\n  shapes:\n    ball: {radus: 1e-3}\n"), "did you mean 'radius'?");
}

TEST(Config, SeveralUnknownKeysAreAllReported) {
  const std::string e = error_of("simulate:\n  end_tme: 1\n  frmes: 2\n");
  EXPECT_HAS(e, "2 configuration problems");
  EXPECT_HAS(e, "end_tme");
  EXPECT_HAS(e, "frmes");
}

TEST(Config, WrongTypeSaysWhatIsExpected) {
  std::string e = error_of("simulate:\n  end_time: soon\n");
  EXPECT_HAS(e, "simulate.end_time (run.yaml, line 2, column 13)");
  EXPECT_HAS(e, "expected a number in s, got 'soon'");
  EXPECT_HAS(error_of("simulate:\n  frames: 2.5\n"), "expected a whole number");
  EXPECT_HAS(error_of("simulate:\n  checkpoint: maybe\n"), "expected true or false");
  EXPECT_HAS(error_of("scene:\n  gravity: [0, -9.81]\n"), "expected a list of 3 numbers");
  EXPECT_HAS(error_of("simulate:\n  time_step: never\n"), "expected 'auto' or a number");
  EXPECT_HAS(error_of("simulate: 3\n"), "expected a map of settings");
}

TEST(Config, OutOfRangeStatesTheAllowedRange) {
  std::string e = error_of("simulate:\n  end_time: -1\n");
  EXPECT_HAS(e, "value -1 is out of range; allowed: > 0 s");
  EXPECT_HAS(error_of("simulate:\n  frames: 0\n"), "allowed: in [1, 1000]");
  EXPECT_HAS(error_of("", {"simulate.end_time=0"}), "--set simulate.end_time=0");
}

TEST(Config, ChoicesListTheValidValuesAndSuggest) {
  const std::string e = error_of("simulate:\n  contact_law: tracton\n");
  EXPECT_HAS(e, "not one of: per_node, traction");
  EXPECT_HAS(e, "did you mean 'traction'?");
}

TEST(Config, RequiredKeys) {
  EXPECT_HAS(error_of("scene:\n  grains:\n    - {position: [0, 0, 0]}\n"), "required setting 'scene.grains[0].shape'");
}

TEST(Config, SetAddressesListItemsAndParsesYamlValues) {
  Options o = load("scene:\n  grains:\n    - {shape: a}\n", {"scene.grains[0].position=[1, 2, 3]"});
  ASSERT_EQ(o.grains.size(), 1u);
  EXPECT_DOUBLE_EQ(o.grains[0].position[1], 2.0);
  EXPECT_HAS(error_of("", {"simulate.end_tme=1"}), "'simulate.end_tme' (--set simulate.end_tme=1)");
  EXPECT_HAS(error_of("scene:\n  grains: []\n", {"scene.grains[2].shape=a"}), "has no item 2");
  EXPECT_THROW(load("", {"noequals"}), ConfigError);
  EXPECT_THROW(load("", {"simulate.end_time="}), ConfigError);
}

TEST(Config, LaterFilesMergeMapsAndReplaceValues) {
  config::Document doc;
  doc.merge_text("simulate:\n  end_time: 1\n  frames: 5\n", "a.yaml");
  doc.merge_text("simulate:\n  frames: 7\n", "b.yaml");
  Options o;
  auto root = doc.root();
  o.read(root);
  doc.check_unused();
  EXPECT_DOUBLE_EQ(o.end_time, 1.0);
  EXPECT_EQ(o.frames, 7);
}

TEST(Config, SyntaxErrorsAndDuplicateKeysGiveTheLine) {
  EXPECT_HAS(error_of("simulate:\n  end_time: [1\n"), "YAML syntax error");
  EXPECT_HAS(error_of("simulate:\n  end_time: 1\n  end_time: 2\n"), "duplicate key 'simulate.end_time'");
  EXPECT_HAS(error_of("- a\n- b\n"), "top level must be a map");
}

TEST(Config, ForeignSectionsAreAcceptedButNotChecked) {
  config::Document doc;
  doc.merge_text("simulate: {end_time: 1}\nsegment: {anything: 1}\n", "run.yaml");
  doc.allow_foreign_sections({"segment"});
  Options o;
  auto root = doc.root();
  o.read(root);
  EXPECT_NO_THROW(doc.check_unused());
}

TEST(Config, PrintedConfigParsesBackToTheSameConfig) {
  config::Document doc;
  doc.merge_text("simulate:\n  end_time: 0.125\n  time_step: 2.5e-7\nscene:\n  grains:\n    - {shape: a, position: [1e-3, 0, 2]}\n"
                 "  shapes:\n    a: {radius: 4.25e-4}\n",
                 "run.yaml");
  Options o;
  auto root = doc.root();
  o.read(root);
  const std::string text = doc.resolved_yaml();
  EXPECT_HAS(text, "# s; > 0; simulated time");
  config::Document again;
  again.merge_text(text, "printed.yaml");
  Options p;
  auto root2 = again.root();
  p.read(root2);
  again.check_unused();
  EXPECT_EQ(again.resolved_yaml(), text);
  EXPECT_DOUBLE_EQ(p.end_time, 0.125);
  EXPECT_DOUBLE_EQ(*p.time_step, 2.5e-7);
  EXPECT_DOUBLE_EQ(p.grains[0].position[0], 1e-3);
  EXPECT_DOUBLE_EQ(p.shapes[0].second, 4.25e-4);
}

TEST(Config, RangeDescriptions) {
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::closed(0, 1).describe(), "in [0, 1]");
  EXPECT_EQ(Range::open_closed(0, 1).describe(), "in (0, 1]");
  EXPECT_TRUE(Range::closed(0, 1).contains(1));
  EXPECT_FALSE(Range::open_closed(0, 1).contains(0));
  EXPECT_EQ(config::format_number(0.45), "0.45");
  EXPECT_EQ(config::format_number(2000), "2000");
  EXPECT_EQ(config::format_number(1e-6), "1e-06");
}

// --print-config: a section's comment is a line of its own above the section, at its
// indentation, never the end of the previous key's line; values keep theirs.
TEST(Config, PrintedSectionCommentsStandOnTheirOwnLines) {
  config::Document doc;
  doc.merge_text("simulate:\n  axes: x\nscene:\n  grains:\n    - {shape: a}\n    - {shape: b, contact: {fixed: true}}\n",
                 "run.yaml");
  auto root = doc.root();
  auto simulate = root.section("simulate", "time integration");
  std::string axes = "xyz";
  simulate.read("axes", axes, {"", {}, "cut axes"});
  auto scene = root.section("scene", "what is simulated");
  double g = -9.81;
  scene.read("gravity", g, {"m/s^2"});
  auto material = scene.section("material", "grain material");
  double density = 2500;
  material.read("density", density, {"kg/m^3", Range::positive()});
  ASSERT_EQ(scene.list_size("grains"), 2u);
  for (size_t i = 0; i < 2; ++i) {
    // The first item's section comes after a value, the second's first of all.
    auto item = scene.list_item("grains", i);
    std::string shape;
    if (i == 0) item.read("shape", shape);
    auto nested = item.section("contact", "per-grain contact");
    bool fixed = false;
    nested.read("fixed", fixed);
    if (i == 1) item.read("shape", shape);
  }
  const std::string text = doc.resolved_yaml();
  EXPECT_EQ(text,
            "# time integration\n"
            "simulate:\n"
            "  axes: x  # cut axes\n"
            "# what is simulated\n"
            "scene:\n"
            "  gravity: -9.81  # m/s^2\n"
            "  # grain material\n"
            "  material:\n"
            "    density: 2500  # kg/m^3; > 0\n"
            "  grains:\n"
            "    - shape: a\n"
            "      # per-grain contact\n"
            "      contact:\n"
            "        fixed: false\n"
            "      # per-grain contact\n"
            "    - contact:\n"
            "        fixed: true\n"
            "      shape: b\n");
  EXPECT_EQ(YAML::Dump(YAML::Load(text)), YAML::Dump(YAML::Load(doc.resolved_yaml(false))));
  EXPECT_EQ(YAML::Load(text)["scene"]["grains"][1]["contact"]["fixed"].as<bool>(), true);
}
