// Progress lines on a pipe: "tool: label: …", the label left out when it is the tool's own name
// (a loop of simulate labelled "simulate" reads "simulate: 50.0% …", not "simulate: simulate: …").
#include <gtest/gtest.h>

#include <string>

#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"

using namespace idem;

namespace {
// What a loop of two halves prints on stderr (a pipe here, so plain lines), every update shown.
std::string lines_of(const std::string& tool, const std::string& label) {
  log::set_tool_name(tool);
  Progress::set_plain_interval(0);
  testing::internal::CaptureStderr();
  {
    Progress p(label, 2, "steps");
    p.advance();
    p.finish();
  }
  Progress::set_plain_interval(10);
  return testing::internal::GetCapturedStderr();
}
}  // namespace

TEST(Progress, TheToolIsNamedOnceWhenTheLabelIsItsName) {
  const std::string out = lines_of("simulate", "simulate");
  EXPECT_EQ(out.find("simulate: simulate"), std::string::npos) << out;
  EXPECT_EQ(out.rfind("simulate: 50.0%  1/2", 0), 0u) << out;
  EXPECT_NE(out.find("\nsimulate: done, 1 steps in "), std::string::npos) << out;
}

TEST(Progress, AnotherLabelFollowsTheToolName) {
  const std::string out = lines_of("segment", "watershed");
  EXPECT_EQ(out.rfind("segment: watershed: 50.0%  1/2", 0), 0u) << out;
  EXPECT_NE(out.find("\nsegment: watershed: done, 1 steps in "), std::string::npos) << out;
}
