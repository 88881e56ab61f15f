// bench_edt: times idem's exact EDT (image::distance_map) on the solid of a labels.h5 volume and
// writes one CSV row; optionally saves the mask and the distance map so that a peer (SciPy's
// distance_transform_edt, bench/scipy_edt.py) can be timed on the same volume and compared.
//
//   bench_edt LABELS.h5 --threads N [--repeat R] [--save FILE.h5] [--case NAME]
// CSV (stdout): tool,case,voxels,threads,best_s,median_s,mvoxels_per_s
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "idem/core/parallel.hpp"
#include "idem/core/timer.hpp"
#include "idem/image/edt.hpp"
#include "idem/io/h5.hpp"
#include "idem/io/labels_file.hpp"

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: bench_edt LABELS.h5 --threads N [--repeat R] [--save FILE.h5] [--case NAME]\n");
    return 1;
  }
  std::string labels = argv[1], save, name = "volume";
  int threads = 1, repeat = 5;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--threads")) threads = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--repeat")) repeat = std::atoi(argv[i + 1]);
    else if (!std::strcmp(argv[i], "--save")) save = argv[i + 1];
    else if (!std::strcmp(argv[i], "--case")) name = argv[i + 1];
  }
  try {
    idem::set_thread_count(threads);
    const auto vol = idem::io::read_labels(labels);
    idem::Array3<std::uint8_t> mask(vol.labels.nz(), vol.labels.ny(), vol.labels.nx());
    for (size_t i = 0; i < mask.size(); ++i) mask.data()[i] = vol.labels.data()[i] ? 1 : 0;
    std::vector<double> t;
    idem::Array3<float> d;
    for (int r = 0; r < repeat; ++r) {
      idem::Timer timer;
      d = idem::image::distance_map(mask);
      t.push_back(timer.seconds());
    }
    std::sort(t.begin(), t.end());
    std::printf("idem,%s,%zu,%d,%.6f,%.6f,%.3f\n", name.c_str(), mask.size(), threads, t.front(), t[t.size() / 2],
                mask.size() / t.front() / 1e6);
    if (!save.empty()) {
      auto f = idem::h5::File::create(save);
      const auto s = mask.shape();
      f.root().write("mask", mask.data(), {s[0], s[1], s[2]}, {"", 1});
      f.root().write("distance", d.data(), {s[0], s[1], s[2]}, {"voxels", 1});
      f.commit();
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_edt: %s\n", e.what());
    return 2;
  }
  return 0;
}
