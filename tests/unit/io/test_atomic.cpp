#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "idem/io/atomic_output.hpp"

using namespace idem;
namespace fs = std::filesystem;

namespace {
fs::path scratch(const std::string& name) {
  fs::path d = fs::path(IDEM_BINARY_DIR) / "test-work" / "unit_atomic";
  fs::create_directories(d);
  fs::remove_all(d / name);
  return d / name;
}
}  // namespace

TEST(Atomic, FileAppearsOnlyOnCommitAndReplacesTheOld) {
  const fs::path p = scratch("a.txt");
  io::write_text_file(p, "old");
  {
    io::AtomicOutput out(p);
    std::ofstream(out.temp_path()) << "new";
    EXPECT_EQ(io::read_text_file(p), "old");
    out.commit();
  }
  EXPECT_EQ(io::read_text_file(p), "new");
}

TEST(Atomic, UncommittedOutputIsRemoved) {
  const fs::path p = scratch("b.txt");
  fs::path temp;
  {
    io::AtomicOutput out(p);
    temp = out.temp_path();
    std::ofstream(temp) << "partial";
  }
  EXPECT_FALSE(fs::exists(p));
  EXPECT_FALSE(fs::exists(temp));
}

TEST(Atomic, DirectoryOutputReplacesAnExistingFolder) {
  const fs::path d = scratch("dir_out");
  fs::create_directories(d);
  std::ofstream(d / "stale.txt") << "x";
  {
    io::AtomicOutput out(d, io::AtomicOutput::Kind::kDirectory);
    std::ofstream(out.temp_path() / "fresh.txt") << "y";
    out.commit();
  }
  EXPECT_TRUE(fs::exists(d / "fresh.txt"));
  EXPECT_FALSE(fs::exists(d / "stale.txt"));
}

TEST(Atomic, CreatesMissingParentFolders) {
  const fs::path p = scratch("deep") / "x" / "y.txt";
  io::write_text_file(p, "z");
  EXPECT_EQ(io::read_text_file(p), "z");
}
