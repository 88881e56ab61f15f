// The sweep's plan and its assignment of runs to ranks (lib/sweep): what runs, in which order,
// and that longest-first leaves no rank idle while another has a queue.
#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <set>

#include "idem/core/error.hpp"
#include "idem/sweep/sweep.hpp"

using namespace idem::sweep;

TEST(SweepPlan, DryRunsFirstThenWetMembersAscending) {
  SweepOptions o;
  o.assemblies = "asm";
  o.morphologies = {20, 1, 10};
  const std::vector<Task> t = plan(o, "out");
  ASSERT_EQ(t.size(), 6u);
  const char* ids[] = {"M01", "M10", "M20"};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(t[i].id, ids[i % 3]);
    EXPECT_EQ(t[i].condition, i < 3 ? "dry" : "wet");
    EXPECT_EQ(t[i].input, std::string("asm/") + ids[i % 3] + ".h5");
    EXPECT_EQ(t[i].output, std::string("out/runs/") + ids[i % 3] + "_" + t[i].condition + ".h5");
    EXPECT_EQ(t[i].cost, i < 3 ? 1.0 : o.wet_cost);
  }
  o.morphologies.clear();
  o.conditions = {"wet"};
  const std::vector<Task> all = plan(o, "out");
  ASSERT_EQ(all.size(), 20u);
  EXPECT_EQ(all.front().id, "M01");
  EXPECT_EQ(all.back().id, "M20");
  EXPECT_EQ(all.back().condition, "wet");
}

// Graham's bound for longest-processing-time-first: every rank's load is within the largest
// task's cost of every other's (a rank is given a task only while it is the least loaded).
TEST(SweepAssign, EveryRunOnceAndTheLoadsBalanced) {
  SweepOptions o;
  o.assemblies = "asm";
  const std::vector<Task> tasks = plan(o, "out");  // 20 dry (cost 1) + 20 wet (cost 6)
  for (int ranks : {1, 2, 3, 7, 16, 64}) {
    const auto a = assign(tasks, ranks);
    ASSERT_EQ(static_cast<int>(a.size()), ranks);
    std::multiset<std::size_t> seen;
    std::vector<double> load;
    for (const auto& list : a) {
      double l = 0;
      for (std::size_t t : list) {
        seen.insert(t);
        l += tasks[t].cost;
      }
      load.push_back(l);
    }
    ASSERT_EQ(seen.size(), tasks.size()) << ranks << " ranks";
    for (std::size_t t = 0; t < tasks.size(); ++t) EXPECT_EQ(seen.count(t), 1u) << "task " << t;
    const double hi = *std::max_element(load.begin(), load.end()), lo = *std::min_element(load.begin(), load.end());
    if (ranks <= 40) {
      EXPECT_LE(hi - lo, o.wet_cost) << ranks << " ranks";
    } else {
      EXPECT_EQ(hi, o.wet_cost);  // more ranks than runs: one run at most each, idle ranks
    }
    // Each rank runs its wet runs before its dry ones (the long ones first).
    for (const auto& list : a)
      for (std::size_t i = 1; i < list.size(); ++i) EXPECT_GE(tasks[list[i - 1]].cost, tasks[list[i]].cost);
  }
  // Two ranks, 20 + 20 runs: 70 dry-run units each.
  const auto two = assign(tasks, 2);
  for (const auto& list : two) {
    double l = 0;
    for (std::size_t t : list) l += tasks[t].cost;
    EXPECT_EQ(l, 70.0);
  }
  EXPECT_THROW(assign(tasks, 0), idem::ConfigError);
}

// A grid crosses its values with the members and conditions: every combination once, the last
// key fastest, each in its own folder, its --set assignments in the grid's order.
TEST(SweepGrid, EveryCombinationInItsOwnFolder) {
  SweepOptions o;
  o.assemblies = "asm";
  o.morphologies = {1, 20};
  o.conditions = {"dry"};
  o.add_grid("scene.material.global_damping=[0, 20]", "--grid");
  o.add_grid("simulate.safety=[0.25,0.5]", "--grid");
  const std::vector<Combination> c = combinations(o.grid);
  ASSERT_EQ(c.size(), 4u);
  EXPECT_EQ(c[0].folder, "global_damping=0/safety=0.25");
  EXPECT_EQ(c[1].folder, "global_damping=0/safety=0.5");
  EXPECT_EQ(c[3].folder, "global_damping=20/safety=0.5");
  EXPECT_EQ(c[2].sets, (std::vector<std::string>{"scene.material.global_damping=20", "simulate.safety=0.25"}));
  const std::vector<Task> t = plan(o, "out");
  ASSERT_EQ(t.size(), 8u);
  EXPECT_EQ(t[0].output, "out/global_damping=0/safety=0.25/runs/M01_dry.h5");
  EXPECT_EQ(t[7].output, "out/global_damping=20/safety=0.5/runs/M20_dry.h5");
  EXPECT_EQ(t[5].combination, 2u);
  // No grid: one empty combination, the folders of the plain sweep.
  EXPECT_EQ(combinations({}).size(), 1u);
  EXPECT_TRUE(combinations({}).front().folder.empty());
}

// Two keys with the same last component are named in full; a value's odd characters become _.
TEST(SweepGrid, FolderNamesStayUnambiguous) {
  SweepOptions o;
  o.add_grid("scene.material.friction=[0.3]", "a");
  o.add_grid("walls.friction=[side wall]", "b");
  const std::vector<Combination> c = combinations(o.grid);
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].folder, "scene.material.friction=0.3/walls.friction=side_wall");
}

TEST(SweepGrid, BadGridsAreRefusedNamingThem) {
  auto refused = [](const std::string& g) {
    SweepOptions o;
    o.add_grid("simulate.safety=[0.25]", "first");
    try {
      o.add_grid(g, "--grid " + g);
    } catch (const idem::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refused("simulate.safety=[0.5]").find("already in the grid"), std::string::npos);
  EXPECT_NE(refused("safety=[0.5]").find("not a configuration key"), std::string::npos);
  EXPECT_NE(refused("scene.material.friction=[]").find("has no values"), std::string::npos);
  EXPECT_NE(refused("scene.material.friction=[0.3, 0.3]").find("twice"), std::string::npos);
  EXPECT_NE(refused("scene.gravity=[[0, 0, -9.81]]").find("not a single value"), std::string::npos);
  EXPECT_NE(refused("sweep.end_time=[0.1]").find("not of the runs"), std::string::npos);
  EXPECT_NE(refused("analyze.keys=[a.b]").find("not of the runs"), std::string::npos);
  EXPECT_NE(refused("scene.material.friction").find("expected KEY="), std::string::npos);
  EXPECT_TRUE(refused("scene.material.friction=0.3").empty());  // one value, no list
}
