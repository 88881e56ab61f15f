// analyze's figures (paper §3): trajectories (fig. 10), velocity snapshots (fig. 9), mean kinetic
// energy against time (figs. 10 insets and 12 I), displacement against sphericity with the fit
// (fig. 11) and the maximum energies (fig. 12 II). All in the paper's units (d, √(d/g), m·g·d),
// except speed in the snapshots, in m/s.
#pragma once

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "idem/analysis/fit.hpp"
#include "idem/analysis/measures.hpp"
#include "idem/analysis/run_data.hpp"

namespace idem::analysis::figures {

// Grain paths in the x-z plane, one panel per run side by side, coloured by initial height.
void trajectories(const std::filesystem::path& png, const std::string& condition,
                  const std::vector<const RunData*>& runs, const std::vector<RunSummary>& summaries);

// Grains as discs coloured by speed: one row per run, one column per time (nearest frame).
void snapshots(const std::filesystem::path& png, const std::string& condition,
               const std::vector<const RunData*>& runs, const std::vector<double>& times);

struct EnergyCurve {
  std::string label;
  EnergySeries series;
};
// E_x/mgd (top) and E_z/mgd (bottom) against t/√(d/g), one curve per run.
void energy(const std::filesystem::path& png, const std::string& condition, const std::vector<EnergyCurve>& curves);

// x_disp (top, with the fit of each condition) and z_disp (bottom) against sphericity.
void displacement(const std::filesystem::path& png, const std::vector<RunSummary>& runs,
                  const std::map<std::string, ExponentialFit>& fits);

// The largest E_x/mgd (top) and E_z/mgd (bottom) of each run against sphericity.
void energy_max(const std::filesystem::path& png, const std::vector<RunSummary>& runs);

}  // namespace idem::analysis::figures
