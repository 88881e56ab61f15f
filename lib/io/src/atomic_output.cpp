#include "idem/io/atomic_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "idem/core/error.hpp"
#include "idem/core/strings.hpp"

namespace idem::io {

namespace fs = std::filesystem;

namespace {
std::atomic<int> g_counter{0};

void sync_path(const fs::path& p) {
  const int fd = ::open(p.c_str(), O_RDONLY);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}
}  // namespace

AtomicOutput::AtomicOutput(fs::path final_path, Kind kind) : final_(std::move(final_path)), kind_(kind) {
  if (final_.empty()) throw IoError("no output path given");
  if (final_.filename().empty()) final_ = final_.parent_path();
  fs::path dir = final_.parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw IoError(cat("cannot create the folder '", dir.string(), "': ", ec.message()));
  temp_ = dir / cat(".", final_.filename().string(), ".part-", ::getpid(), "-", g_counter++);
  if (kind_ == Kind::kDirectory) {
    fs::create_directory(temp_, ec);
    if (ec) throw IoError(cat("cannot create the folder '", temp_.string(), "': ", ec.message()));
  }
}

AtomicOutput::~AtomicOutput() {
  if (!committed_) discard();
}

void AtomicOutput::discard() noexcept {
  std::error_code ec;
  fs::remove_all(temp_, ec);
}

void AtomicOutput::commit() {
  if (committed_) return;
  std::error_code ec;
  if (!fs::exists(temp_, ec))
    throw IoError(cat("internal: the temporary output '", temp_.string(), "' was never written"));
  if (kind_ == Kind::kFile) sync_path(temp_);
  if (kind_ == Kind::kDirectory && fs::exists(final_, ec)) {
    // rename(2) cannot replace a non-empty folder: move the old one aside first.
    const fs::path old = final_.parent_path() / cat(".", final_.filename().string(), ".old-", ::getpid());
    fs::rename(final_, old, ec);
    if (ec) throw IoError(cat("cannot replace '", final_.string(), "': ", ec.message()));
    fs::rename(temp_, final_, ec);
    if (ec) {
      fs::rename(old, final_);
      throw IoError(cat("cannot rename '", temp_.string(), "' to '", final_.string(), "': ", ec.message()));
    }
    fs::remove_all(old, ec);
  } else {
    if (fs::is_directory(final_, ec) && kind_ == Kind::kFile)
      throw IoError(cat("cannot write '", final_.string(), "': it is a folder"));
    fs::rename(temp_, final_, ec);
    if (ec)
      throw IoError(cat("cannot rename '", temp_.string(), "' to '", final_.string(), "': ", ec.message()));
  }
  sync_path(final_.parent_path().empty() ? fs::path(".") : final_.parent_path());
  committed_ = true;
}

void write_text_file(const fs::path& path, const std::string& content) {
  AtomicOutput out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary);
    if (!f) throw IoError(cat("cannot write '", out.temp_path().string(), "': ", std::strerror(errno)));
    f << content;
    f.flush();
    if (!f) throw IoError(cat("cannot write '", path.string(), "': disk full or I/O error"));
  }
  out.commit();
}

std::string read_text_file(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw IoError(cat("cannot read '", path.string(), "': ", std::strerror(errno)));
  std::stringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

}  // namespace idem::io
