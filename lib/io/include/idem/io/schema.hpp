// Schema names and versions of idem's files (docs/file-formats.md). A reader accepts files
// whose major version matches; a minor version adds fields only.
#pragma once

namespace idem::schema {

struct Id {
  const char* name;
  const char* version;
  int major;
};

inline constexpr Id kLabels{"idem/labels", "1.0", 1};
inline constexpr Id kGrains{"idem/grains", "1.0", 1};
inline constexpr Id kAssembly{"idem/assembly", "1.0", 1};
// Runs are H5MD 1.1 files; the root `schema` attribute names idem's layout inside them.
inline constexpr Id kRun{"idem/run", "1.0", 1};

}  // namespace idem::schema
