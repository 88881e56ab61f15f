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
