#include <gtest/gtest.h>

#include "idem/core/cli.hpp"
#include "idem/core/error.hpp"

using namespace idem;

namespace {
std::vector<cli::Flag> flags() {
  return {{"help", 'h', "", "help"},
          {"output", 'o', "PATH", "output"},
          {"set", 0, "KEY=VALUE", "set", true},
          {"quiet", 'q', "", "quiet"}};
}
}  // namespace

TEST(Cli, ParsesLongShortInlineAndPositional) {
  auto p = cli::parse(flags(), {"in.h5", "-o", "out.h5", "--set=a.b=1", "--set", "c=2", "-q", "more"});
  EXPECT_EQ(p.get("output"), "out.h5");
  EXPECT_EQ(p.all("set"), (std::vector<std::string>{"a.b=1", "c=2"}));
  EXPECT_TRUE(p.has("quiet"));
  EXPECT_EQ(p.positional(), (std::vector<std::string>{"in.h5", "more"}));
  auto q = cli::parse(flags(), {"-oout.h5", "--", "-not-a-flag"});
  EXPECT_EQ(q.get("output"), "out.h5");
  EXPECT_EQ(q.positional(), (std::vector<std::string>{"-not-a-flag"}));
}

TEST(Cli, UnknownFlagIsAUsageErrorThatNamesItAndSuggests) {
  try {
    cli::parse(flags(), {"--outptu", "x"});
    FAIL() << "expected UsageError";
  } catch (const UsageError& e) {
    EXPECT_EQ(e.code(), ExitCode::kUsage);
    EXPECT_NE(std::string(e.what()).find("'--outptu'"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("did you mean '--output'"), std::string::npos);
  }
  EXPECT_THROW(cli::parse(flags(), {"-x"}), UsageError);
}

TEST(Cli, MissingValueRepeatedFlagAndValueForSwitchAreErrors) {
  EXPECT_THROW(cli::parse(flags(), {"-o"}), UsageError);
  EXPECT_THROW(cli::parse(flags(), {"-o", "a", "-o", "b"}), UsageError);
  EXPECT_THROW(cli::parse(flags(), {"--quiet=yes"}), UsageError);
}

TEST(Cli, NegativeNumbersArePositional) {
  auto p = cli::parse(flags(), {"-1.5", "-3"});
  EXPECT_EQ(p.positional(), (std::vector<std::string>{"-1.5", "-3"}));
}
