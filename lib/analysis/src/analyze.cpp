#include "idem/analysis/analyze.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <sstream>

#include "figures.hpp"
#include "idem/analysis/paraview.hpp"
#include "idem/core/error.hpp"
#include "idem/core/log.hpp"
#include "idem/core/progress.hpp"
#include "idem/core/strings.hpp"
#include "idem/io/atomic_output.hpp"
#include "idem/io/tool.hpp"

namespace idem::analysis {

namespace fs = std::filesystem;
using config::Range;

const config::OptionTable<AnalyzeOptions>& AnalyzeOptions::options() {
  using O = AnalyzeOptions;
  static const config::OptionTable<O> table{
      {{"deposit_gap", &O::deposit_gap,
       {"d", Range::positive(), "largest free gap along x between a grain and the deposit behind it (runout)"}},
      {"rest_speed", &O::rest_speed,
       {"m/s", Range::positive(), "deposit grains faster than this at the last frame are reported as still moving"}},
      {"energy_rows", &O::energy_rows, {"", Range::at_least(2), "rows per run in energy.csv at most (every k-th sample)"}},
      {"trajectory_morphologies", &O::trajectory_morphologies,
       {"", Range::at_least(0), "runs drawn in trajectories and snapshots (none found: least and most spherical)"}},
      {"snapshot_times", &O::snapshot_times,
       {"s", Range::non_negative(), "snapshot times; empty: the paper's (dry 0, 0.075, 0.175; wet 0.0125, 0.15, 0.3)"}},
      {"energy_morphologies", &O::energy_morphologies,
       {"", Range::at_least(0), "energy curves drawn when a condition has more than 10 runs"}},
      {"plots", &O::plots, {"", {}, "write the PNG figures"}},
      {"paraview", &O::paraview, {"", {}, "write RUN.xdmf and RUN.paraview.h5 for ParaView"}},
      {"keys", &O::keys,
       {"", {}, "configuration keys (section.key, e.g. scene.material.global_damping) whose value in each run "
                "becomes a table column and splits the fits, pairs and figure series"}}},
      {{"keys", [](const O& o) -> std::string {
         for (std::size_t i = 0; i < o.keys.size(); ++i) {
           const std::string& k = o.keys[i];
           if (k.empty() || k.find('.') == std::string::npos || k.front() == '.' || k.back() == '.' ||
               k.find_first_of(" ,=[]") != std::string::npos)
             return cat("'", k, "' is not a configuration key (section.key, e.g. scene.material.friction)");
           for (std::size_t j = 0; j < i; ++j)
             if (o.keys[j] == k) return cat("'", k, "' is given twice");
         }
         return "";
       }}}};
  return table;
}

void AnalyzeOptions::read(config::Section& root) {
  config::Section s = root.section("analyze", "runout, displacement fits, energies and plots");
  options().read(s, *this);
}

void AnalyzeOptions::check() const { options().check(*this, "analyze"); }

namespace {

// A number for the CSV files: shortest faithful text, "nan" when not finite.
std::string num(double v) {
  if (std::isnan(v)) return "nan";
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-inf";
  char b[40];
  std::snprintf(b, sizeof b, "%.10g", v);
  return b;
}

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += c == '"' ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}

// Names for the runs: the file stems, made unique with the parent folder (then a counter).
std::vector<std::string> run_names(const std::vector<std::string>& paths) {
  std::vector<std::string> names;
  std::map<std::string, int> count;
  for (const auto& p : paths) ++count[fs::path(p).stem().string()];
  std::set<std::string> used;
  for (const auto& p : paths) {
    std::string name = fs::path(p).stem().string();
    if (count[name] > 1) {
      const std::string parent = fs::absolute(p).parent_path().filename().string();
      if (!parent.empty()) name = parent + "_" + name;
    }
    std::string unique = name;
    for (int k = 2; used.count(unique); ++k) unique = cat(name, "_", k);
    used.insert(unique);
    names.push_back(unique);
  }
  return names;
}

bool contains(const std::vector<int>& v, int x) { return std::find(v.begin(), v.end(), x) != v.end(); }

// The run's value of `key` (AnalyzeOptions::keys says which value that is).
std::string key_value(const RunData& run, const std::string& key) {
  if (run.config.empty())
    throw SchemaError(cat(run.path, ": the run keeps no configuration (root attribute 'config'), so analyze.keys ",
                          "cannot read '", key, "' from it"));
  const std::optional<std::string> v = config::value_text(run.config, key, run.path);
  if (!v)
    throw ConfigError(cat("analyze.keys: '", key, "' is not a setting of ", run.path,
                          " (its configuration has no such key; print the keys with simulate --print-config)"));
  const std::string material = "scene.material.";
  if (run.morphology > 0 && key.rfind(material, 0) == 0) {
    bool overridden = false;
    for (const std::string& o : run.overrides) overridden = overridden || o.rfind(key + ":", 0) == 0;
    if (!overridden) return "assembly";
  }
  return *v;
}

// A group's label ("dry", or "dry, global_damping=0, safety=0.5") and its tag in file names
// ("dry", "dry_global_damping-0_safety-0.5": config::file_safe's characters only).
std::string group_label(const std::string& condition, const std::vector<std::string>& names,
                        const std::vector<std::string>& values) {
  std::string label = condition;
  for (std::size_t i = 0; i < names.size(); ++i) label += cat(", ", names[i], "=", values[i]);
  return label;
}
std::string group_tag(const std::string& condition, const std::vector<std::string>& names,
                      const std::vector<std::string>& values) {
  std::string tag = condition;
  for (std::size_t i = 0; i < names.size(); ++i) tag += "_" + names[i] + "-" + config::file_safe(values[i]);
  return tag;
}

// Per group (groups[i] is run i's), the runs to draw in the trajectory and snapshot figures:
// those whose morphology is listed, else the least and the most spherical.
std::map<std::string, std::vector<size_t>> pick_trajectory_runs(const std::vector<RunData>& headers,
                                                                const std::vector<std::string>& groups,
                                                                const std::vector<int>& morphologies) {
  std::map<std::string, std::vector<size_t>> out;
  std::set<std::string> conditions(groups.begin(), groups.end());
  for (const auto& c : conditions) {
    std::vector<size_t> listed, all;
    for (size_t i = 0; i < headers.size(); ++i)
      if (groups[i] == c) {
        all.push_back(i);
        if (headers[i].morphology > 0 && contains(morphologies, headers[i].morphology)) listed.push_back(i);
      }
    auto by_sphericity = [&](size_t a, size_t b) {
      const double sa = headers[a].mean_sphericity, sb = headers[b].mean_sphericity;
      if (std::isfinite(sa) != std::isfinite(sb)) return std::isfinite(sa);
      if (std::isfinite(sa) && sa != sb) return sa < sb;
      return a < b;
    };
    if (listed.empty()) {
      std::sort(all.begin(), all.end(), by_sphericity);
      listed.push_back(all.front());
      if (all.size() > 1) listed.push_back(all.back());
    }
    // Drawn in the order of the listed morphologies (M01 before M20), else by sphericity.
    std::stable_sort(listed.begin(), listed.end(), [&](size_t a, size_t b) {
      return headers[a].morphology < headers[b].morphology;
    });
    out[c] = listed;
  }
  return out;
}

std::vector<double> snapshot_times_for(const std::string& condition, const std::vector<const RunData*>& runs,
                                       const std::vector<double>& asked) {
  if (!asked.empty()) return asked;
  // The paper's fig. 9 times.
  const std::vector<double> paper = condition == "wet" ? std::vector<double>{0.0125, 0.15, 0.3}
                                                        : std::vector<double>{0.0, 0.075, 0.175};
  double shortest = std::numeric_limits<double>::infinity();
  for (const RunData* r : runs) shortest = std::min(shortest, r->end_time());
  if (shortest >= paper.back()) return paper;
  return {0.0, 0.5 * shortest, shortest};
}

std::string morph_label(const RunSummary& s) {
  if (!std::isfinite(s.mean_sphericity)) return s.name;
  return cat(s.name, " (S = ", num(std::round(s.mean_sphericity * 1000) / 1000), ")");
}

}  // namespace

AnalysisResult analyze(const std::vector<std::string>& paths, const fs::path& results, const AnalyzeOptions& o,
                       const h5::FileInfo& info) {
  o.check();
  if (paths.empty()) throw UsageError("no runs given");
  // Check every input before any work: a wrong file fails fast and nothing is written.
  std::vector<std::string> names = run_names(paths);
  std::vector<RunData> headers;
  const std::vector<std::string> knames = config::short_key_names(o.keys);
  std::vector<std::vector<std::string>> values(paths.size());
  std::vector<std::string> group(paths.size()), tag(paths.size());
  std::map<std::string, std::string> group_tags;  // label -> file tag
  std::vector<std::string> group_order;           // conditions in order, then first appearance
  for (size_t k = 0; k < paths.size(); ++k) {
    headers.push_back(read_run_header(paths[k]));
    headers.back().name = names[k];
    if (!(headers.back().g() > 0))
      log::warn(paths[k], ": gravity is zero; times and energies in units of sqrt(d/g) and m g d are undefined (nan)");
    for (const std::string& key : o.keys) values[k].push_back(key_value(headers.back(), key));
    group[k] = group_label(headers.back().condition, knames, values[k]);
    tag[k] = group_tag(headers.back().condition, knames, values[k]);
    if (!group_tags.count(group[k])) group_order.push_back(group[k]);
    group_tags[group[k]] = tag[k];
  }
  if (!o.keys.empty()) {
    // Runs of a grid share their file names: each is named by its file and its keys' values
    // (M01_dry_global_damping-0_safety-0.5), made unique with a counter if need be.
    std::set<std::string> used;
    for (size_t k = 0; k < paths.size(); ++k) {
      const std::string name = fs::path(paths[k]).stem().string() + tag[k].substr(headers[k].condition.size());
      std::string unique = name;
      for (int n = 2; used.count(unique); ++n) unique = cat(name, "_", n);
      used.insert(unique);
      names[k] = headers[k].name = unique;
    }
  }
  std::stable_sort(group_order.begin(), group_order.end(), [&](const std::string& a, const std::string& b) {
    return a.substr(0, a.find(',')) < b.substr(0, b.find(','));
  });
  if (!o.keys.empty()) log::info(group_order.size(), " groups of runs by ", join(o.keys));
  const auto trajectory_runs = pick_trajectory_runs(headers, group, o.trajectory_morphologies);
  std::set<size_t> keep;
  for (const auto& [c, v] : trajectory_runs) keep.insert(v.begin(), v.end());

  std::error_code ec;
  fs::create_directories(results, ec);
  if (ec) throw IoError(cat("cannot create the folder '", results.string(), "': ", ec.message()));

  AnalysisResult out;
  std::map<size_t, RunData> kept;
  std::vector<figures::EnergyCurve> curves;
  std::ostringstream energy_csv;
  energy_csv << "run,condition,morphology,t_star,ex_star,ez_star\n";
  Progress progress("analysis", static_cast<std::int64_t>(paths.size()), "runs");
  for (size_t k = 0; k < paths.size(); ++k) {
    RunData run = read_run(paths[k]);
    run.name = names[k];
    RunSummary s = summarize(run, o.deposit_rule());
    s.key_values = values[k];
    s.group = group[k];
    out.runs.push_back(s);
    log::info(s.name, " (", s.group, s.morphology > 0 ? cat(", M", s.morphology) : std::string(), ", S = ",
              num(s.mean_sphericity), ", t = ",
              num(s.end_time), " s, ", s.frames, " frames): x_disp = ", num(s.x_disp), " d, z_disp = ", num(s.z_disp),
              " d, runout = ", num(s.runout), " d (deposit ", s.deposit_grains, " of ", s.grains, " grains",
              s.detached_grains ? cat(", ", s.detached_grains, " detached") : std::string(), ")");
    if (s.moving_grains > 0)
      log::info("  ", s.moving_grains, " deposit grains still move faster than ", num(o.rest_speed),
                " m/s at t = ", num(s.end_time), " s: the deposit has not settled, the runout is provisional");

    const EnergySeries e = normalised_energy(run);
    for (size_t i : decimate(e.t_star.size(), static_cast<size_t>(o.energy_rows)))
      energy_csv << csv_text(s.name) << "," << s.condition << "," << s.morphology << "," << num(e.t_star[i]) << ","
                 << num(e.ex_star[i]) << "," << num(e.ez_star[i]) << "\n";
    // For the figure: a few thousand points per curve are plenty for a 1500-pixel-wide plot,
    // but each kept point is the largest of its stretch, so no peak is lost.
    figures::EnergyCurve curve;
    curve.label = morph_label(s);
    {
      const size_t target = 3000, n = e.t_star.size(), step = std::max<size_t>(1, n / target);
      for (size_t a = 0; a < n; a += step) {
        const size_t b = std::min(n, a + step);
        double ex = e.ex_star[a], ez = e.ez_star[a];
        for (size_t i = a; i < b; ++i) {
          ex = std::max(ex, e.ex_star[i]);
          ez = std::max(ez, e.ez_star[i]);
        }
        curve.series.t_star.push_back(e.t_star[a]);
        curve.series.ex_star.push_back(ex);
        curve.series.ez_star.push_back(ez);
      }
    }
    curves.push_back(std::move(curve));

    if (o.paraview) {
      out.files.push_back(write_paraview_series(run, results, info));
      out.files.push_back(results / (run.name + ".paraview.h5"));
    }
    if (keep.count(k)) kept.emplace(k, std::move(run));
    progress.advance();
  }
  progress.finish();

  // Fits per group (per condition without analyze.keys).
  for (const auto& c : group_order) {
    std::vector<double> sph, xd;
    for (const auto& s : out.runs)
      if (s.group == c) {
        sph.push_back(s.mean_sphericity);
        xd.push_back(s.x_disp);
      }
    std::vector<double> ro;
    for (const auto& s : out.runs)
      if (s.group == c) ro.push_back(s.runout);
    ExponentialFit f = fit_exponential(sph, xd);
    out.fits[c] = f;
    out.spearman_x_disp[c] = spearman(sph, xd);
    out.spearman_runout[c] = spearman(sph, ro);
    log::info(c, ": Spearman rank correlation of S with x_disp ", num(out.spearman_x_disp[c]), ", with the runout ",
              num(out.spearman_runout[c]), " (", sph.size(), " runs)");
    const char* paper = c.rfind("wet", 0) == 0 ? "alpha = 2.6209, beta = 0.5968" : "alpha = 7.0649, beta = 0.0117";
    if (f.ok)
      log::info(c, ": x_disp = beta exp(alpha S) over ", f.points, " runs: alpha = ", num(f.alpha), ", beta = ",
                num(f.beta), ", r2 = ", num(f.r2), " (log-linear start: alpha = ", num(f.alpha_log), ", beta = ",
                num(f.beta_log), "; the paper at t = 0.45 s: ", paper, ")");
    else
      log::warn(c, ": no fit of x_disp = beta exp(alpha S): ", f.why, "; fit.csv has nan for it");
  }

  // Tables.
  std::ostringstream runout;
  runout << "run,morphology,condition,mean_sphericity,mean_roundness,friction,x_disp,z_disp,runout,"
            "mean_sphericity_wadell,end_time,mean_diameter,grains,deposit_grains,detached_grains,moving_grains,"
            "ex_max,ez_max,t_ex_max,t_ez_max,t_ex_end,path";
  std::string key_header;
  for (const std::string& key : o.keys) key_header += "," + csv_text(key);
  auto key_cells = [&](const std::vector<std::string>& v) {
    std::string cells;
    for (const std::string& x : v) cells += "," + csv_text(x);
    return cells;
  };
  runout << key_header << "\n";
  for (size_t k = 0; k < out.runs.size(); ++k) {
    const RunSummary& s = out.runs[k];
    runout << csv_text(s.name) << "," << s.morphology << "," << s.condition << "," << num(s.mean_sphericity) << ","
           << num(s.mean_roundness) << "," << num(s.friction) << "," << num(s.x_disp) << "," << num(s.z_disp) << ","
           << num(s.runout) << "," << num(s.mean_sphericity_wadell) << "," << num(s.end_time) << ","
           << num(s.mean_diameter) << "," << s.grains << "," << s.deposit_grains << "," << s.detached_grains << ","
           << s.moving_grains << "," << num(s.ex_max) << "," << num(s.ez_max) << "," << num(s.t_ex_max) << ","
           << num(s.t_ez_max) << "," << num(s.t_ex_end) << "," << csv_text(paths[k]) << key_cells(s.key_values) << "\n";
  }
  // Dry and wet side by side, per morphology with both (the paper: wet movement is damped and
  // E_x lasts longer; for the most irregular members the wet horizontal displacement exceeds
  // the dry one).
  std::ostringstream pairs;
  pairs << "morphology,mean_sphericity,x_disp_dry,x_disp_wet,wet_exceeds_dry,runout_dry,runout_wet,t_ex_end_dry,"
           "t_ex_end_wet,ex_max_dry,ex_max_wet"
        << key_header << "\n";
  int paired = 0, exceeding = 0;
  std::string exceeding_list;
  for (const RunSummary& d : out.runs) {
    if (d.condition != "dry" || d.morphology <= 0) continue;
    for (const RunSummary& w : out.runs) {
      if (w.condition != "wet" || w.morphology != d.morphology || w.key_values != d.key_values) continue;
      // Displacements grow with the simulated time: only runs of the same length compare.
      if (std::fabs(w.end_time - d.end_time) > 0.01 * std::max(w.end_time, d.end_time)) {
        log::info("dry and wet M", d.morphology, ": not paired (the runs end at ", num(d.end_time), " s and ",
                  num(w.end_time), " s)");
        continue;
      }
      const bool exceeds = w.x_disp > d.x_disp;
      pairs << d.morphology << "," << num(d.mean_sphericity) << "," << num(d.x_disp) << "," << num(w.x_disp) << ","
            << (exceeds ? 1 : 0) << "," << num(d.runout) << "," << num(w.runout) << "," << num(d.t_ex_end) << ","
            << num(w.t_ex_end) << "," << num(d.ex_max) << "," << num(w.ex_max) << key_cells(d.key_values) << "\n";
      ++paired;
      if (exceeds) {
        ++exceeding;
        exceeding_list += cat(exceeding_list.empty() ? "" : " ", "M", d.morphology,
                              o.keys.empty() ? std::string() : cat(" (", d.group.substr(5), ")"));
      }
      break;
    }
  }
  if (paired > 0)
    log::info("dry and wet: ", paired, " morphologies with both; wet x_disp exceeds dry for ", exceeding,
              exceeding ? cat(" (", exceeding_list, ")") : std::string(), " (the paper: M1-M6); dry_vs_wet.csv");
  std::ostringstream fit;
  fit << "condition,alpha,beta,r2,runs,alpha_loglinear,beta_loglinear,spearman_s_x_disp,spearman_s_runout"
      << key_header << "\n";
  for (const auto& c : group_order) {
    const ExponentialFit& f = out.fits.at(c);
    const RunSummary* first = nullptr;
    for (const auto& s : out.runs)
      if (!first && s.group == c) first = &s;
    fit << first->condition << "," << num(f.alpha) << "," << num(f.beta) << "," << num(f.r2) << "," << f.points << ","
        << num(f.alpha_log) << "," << num(f.beta_log) << "," << num(out.spearman_x_disp[c]) << ","
        << num(out.spearman_runout[c]) << key_cells(first->key_values) << "\n";
  }
  auto write = [&](const std::string& name, const std::string& text) {
    io::write_text_file(results / name, text);
    out.files.push_back(results / name);
  };
  write("runout.csv", runout.str());
  write("fit.csv", fit.str());
  write("energy.csv", energy_csv.str());
  if (paired > 0) write("dry_vs_wet.csv", pairs.str());

  if (o.plots) {
    auto png = [&](const std::string& name) {
      out.files.push_back(results / name);
      return results / name;
    };
    for (const auto& c : group_order) {
      const std::string& t = group_tags.at(c);
      const std::string condition = c.substr(0, c.find(','));
      std::vector<const RunData*> runs;
      for (size_t k : trajectory_runs.at(c)) runs.push_back(&kept.at(k));
      figures::trajectories(png("trajectories_" + t + ".png"), c, runs, out.runs);
      figures::snapshots(png("snapshots_" + t + ".png"), c, runs, snapshot_times_for(condition, runs, o.snapshot_times));
      // Energy curves, ordered by sphericity; a long series shows the listed morphologies only.
      std::vector<size_t> idx;
      for (size_t k = 0; k < out.runs.size(); ++k)
        if (out.runs[k].group == c) idx.push_back(k);
      if (idx.size() > 10) {
        std::vector<size_t> listed;
        for (size_t k : idx)
          if (contains(o.energy_morphologies, out.runs[k].morphology)) listed.push_back(k);
        if (!listed.empty()) idx = listed;
        if (idx.size() > 10) idx.resize(10);
      }
      std::stable_sort(idx.begin(), idx.end(), [&](size_t a, size_t b) {
        const double sa = out.runs[a].mean_sphericity, sb = out.runs[b].mean_sphericity;
        if (std::isfinite(sa) != std::isfinite(sb)) return std::isfinite(sa);  // unknown sphericity last
        return std::isfinite(sa) && sa < sb;
      });
      std::vector<figures::EnergyCurve> shown;
      for (size_t k : idx)
        if (!curves[k].series.t_star.empty() && std::isfinite(curves[k].series.t_star.back()))
          shown.push_back(curves[k]);
      if (!shown.empty())
        figures::energy(png("energy_" + t + ".png"), c, shown);
      else
        log::warn("energy_", t, ".png is not drawn: no ", c, " run has gravity, so no energy in units of m g d");
    }
    bool any_sphericity = false;
    for (const auto& s : out.runs) any_sphericity = any_sphericity || std::isfinite(s.mean_sphericity);
    if (any_sphericity) {
      figures::displacement(png("displacement.png"), out.runs, out.fits);
      figures::energy_max(png("energy_max.png"), out.runs);
    } else {
      log::warn("no run knows its sphericity (scenes, not assemblies): displacement.png and energy_max.png are not drawn");
    }
  }
  log::info("wrote ", out.files.size(), " files to ", results.string(), ": runout.csv, fit.csv, energy.csv",
            o.plots ? ", plots" : "", o.paraview ? ", ParaView series (.xdmf)" : "");
  return out;
}

void run_analyze(const AnalyzeOptions& options, io::Context& ctx) {
  if (ctx.mpi().rank() != 0) return;
  analyze(ctx.inputs(), ctx.output(), options, ctx.file_info(kParaviewSchema, kParaviewSchemaVersion));
}

}  // namespace idem::analysis
