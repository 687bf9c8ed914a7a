#include "bench/runner/plots.h"

#include <functional>
#include <map>
#include <set>

namespace ncsfm {
namespace bench {
namespace {

// One plot over the cells of `family` selected by `in_slice`, x = x_of(cell), y = y_of(result).
bool MakePlot(const SweepConfig& config, const SweepResult& result, Family family,
              const std::function<bool(const Cell&)>& in_slice, const std::function<double(const Cell&)>& x_of,
              const std::function<double(const CellResult&)>& y_of, PlotSpec* spec) {
  std::set<double> x_values;
  std::map<std::string, std::map<double, double>> by_method;
  for (const CellResult& r : result.results) {
    if (r.cell.family != family || !in_slice(r.cell)) continue;
    x_values.insert(x_of(r.cell));
    by_method[r.method][x_of(r.cell)] = y_of(r);
  }
  if (x_values.size() < 2) return false;
  for (const auto& method : config.methods) {
    const auto it = by_method.find(method->name());
    if (it == by_method.end()) continue;
    PlotSeries series;
    series.name = method->name();
    for (const auto& [x, y] : it->second) {
      series.x.push_back(x);
      series.y.push_back(y);
    }
    spec->series.push_back(series);
  }
  return true;
}

}  // namespace

std::vector<NamedPlot> MakeStandardPlots(const SweepConfig& config, const SweepResult& result) {
  std::vector<NamedPlot> plots;
  for (Family family : config.families) {
    const std::string name = FamilyName(family);
    const char* unit = TranslationErrorUnit(TranslationErrorKindFor(FamilyCameraClass(family)));
    const std::string n_text = "N = " + std::to_string(config.base_n);
    auto noise_slice = [&](const Cell& c) {
      return c.num_correspondences == config.base_n && c.outlier_ratio == config.base_outlier_ratio;
    };
    auto outlier_slice = [&](const Cell& c) {
      return c.num_correspondences == config.base_n && c.noise_px == config.base_noise_px;
    };
    auto n_slice = [&](const Cell& c) {
      return c.noise_px == config.base_noise_px && c.outlier_ratio == config.base_outlier_ratio;
    };
    auto noise_x = [](const Cell& c) { return c.noise_px; };

    NamedPlot rot{"rot_err_vs_noise_" + name + ".svg", PlotSpec()};
    rot.spec.title = name + ": median rotation error vs noise (" + n_text + ")";
    rot.spec.x_label = "noise (px)";
    rot.spec.y_label = "median rotation error (deg)";
    rot.spec.log_y = true;
    if (MakePlot(config, result, family, noise_slice, noise_x,
                 [](const CellResult& r) { return r.median_rotation_deg; }, &rot.spec)) {
      plots.push_back(rot);
    }

    NamedPlot trans{"trans_err_vs_noise_" + name + ".svg", PlotSpec()};
    trans.spec.title = name + ": median translation error vs noise (" + n_text + ")";
    trans.spec.x_label = "noise (px)";
    trans.spec.y_label = std::string("median translation error (") + unit + ")";
    trans.spec.log_y = true;
    if (MakePlot(config, result, family, noise_slice, noise_x,
                 [](const CellResult& r) { return r.median_translation; }, &trans.spec)) {
      plots.push_back(trans);
    }

    NamedPlot success{"success_vs_outliers_" + name + ".svg", PlotSpec()};
    success.spec.title = name + ": success rate vs outlier ratio (" + n_text + ")";
    success.spec.x_label = "outlier ratio";
    success.spec.y_label = "success rate";
    success.spec.y_min = 0.0;
    success.spec.y_max = 1.0;
    if (MakePlot(config, result, family, outlier_slice, [](const Cell& c) { return c.outlier_ratio; },
                 [](const CellResult& r) { return r.success_rate; }, &success.spec)) {
      plots.push_back(success);
    }

    NamedPlot time{"time_vs_n_" + name + ".svg", PlotSpec()};
    time.spec.title = name + ": median CPU time per call vs N";
    time.spec.x_label = "N (correspondences)";
    time.spec.y_label = "median CPU time per call (us)";
    time.spec.log_x = true;
    time.spec.log_y = true;
    if (MakePlot(config, result, family, n_slice, [](const Cell& c) { return c.num_correspondences; },
                 [](const CellResult& r) { return r.median_cpu_time_us; }, &time.spec)) {
      plots.push_back(time);
    }
  }
  return plots;
}

}  // namespace bench
}  // namespace ncsfm
