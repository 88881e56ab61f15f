// Atomic outputs (docs/command-line.md): everything is written under a temporary name in the
// destination folder (".NAME.part-PID-N") and renamed to its final name only when complete.
// A run that fails, is interrupted or is killed never leaves a file under the final name that
// looks finished. Unless commit() was called, the destructor removes the temporary.
#pragma once

#include <filesystem>
#include <string>

namespace idem::io {

class AtomicOutput {
 public:
  enum class Kind { kFile, kDirectory };

  // Creates the destination folder if needed (IoError if it cannot). For kDirectory the
  // temporary folder is created empty.
  explicit AtomicOutput(std::filesystem::path final_path, Kind kind = Kind::kFile);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  // Where to write now.
  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& final_path() const { return final_; }

  // Renames the temporary to the final name, replacing what was there. IoError on failure.
  void commit();
  // Removes the temporary now (also done by the destructor when not committed).
  void discard() noexcept;
  bool committed() const { return committed_; }

 private:
  std::filesystem::path final_, temp_;
  Kind kind_;
  bool committed_ = false;
};

// Writes `content` to `path` atomically.
void write_text_file(const std::filesystem::path& path, const std::string& content);
// Reads a whole text file; IoError if it cannot.
std::string read_text_file(const std::filesystem::path& path);

}  // namespace idem::io
