// ncsfm_bench: the synthetic benchmark runner. Runs every selected method on identical synthetic two-view
// problems of every selected camera family and writes results.csv, trials.csv, report.md and SVG plots.
//
//   ncsfm_bench --preset=quick --out=/tmp/bench_quick
//   ncsfm_bench --preset=full --threads=2 --out=bench_full
//   ncsfm_bench --preset=robust --threads=2 --out=bench_robust
//   ncsfm_bench --families=rig,pinhole --methods=opengv_17pt,opengv_nonlinear --noise_px=0,1,2 --trials=50
//
// A preset fills every sweep flag that is not given explicitly on the command line.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include <gflags/gflags.h>

#include "bench/runner/markdown_report.h"
#include "bench/runner/method_registry.h"
#include "bench/runner/plots.h"
#include "bench/runner/progress.h"
#include "bench/runner/results_csv.h"
#include "bench/runner/robust_matrix_run.h"
#include "bench/runner/svg_plot.h"
#include "bench/runner/sweep.h"
#include "bench/runner/timed_call.h"

DEFINE_string(preset, "quick",
              "quick (4 trials, RANSAC capped at 100 iterations: under 2 min of CPU per core on 2 cores), full "
              "(8 trials, wider sweeps, RANSAC cap 200, 1 s per call: about 11 min of CPU per core), robust (issue 5: "
              "the robust pipelines side by side, N = 100 and 1000 x 0% and 50% outliers at 1 px, 5 trials, 1 s of CPU "
              "per call: a few minutes), robust_matrix (issue 5's robust test matrix, data_gen/robust_matrix.h: 8 "
              "families x N = 100, 1000 x 30%, 50% outliers x 100 trials of ncsfm's pipeline; --families (its "
              "names), --n, --outlier_ratio, --trials, --ransac_max_iterations (default 100000) override) or none "
              "(flags only)");
DEFINE_string(families, "all", "comma-separated families or 'all' (see --list)");
DEFINE_string(methods, "all", "comma-separated methods or 'all' (see --list)");
DEFINE_string(n, "30,100,300", "N values (correspondences) of the N sweep (preset)");
DEFINE_string(noise_px, "0,0.5,2", "noise values (px at --focal_px, per axis) of the noise sweep (preset)");
DEFINE_string(outlier_ratio, "0,0.25,0.5", "outlier ratios of the outlier sweep (preset)");
DEFINE_int32(base_n, 100, "N of the noise and outlier sweeps (preset)");
DEFINE_double(base_noise_px, 0.5, "noise of the N and outlier sweeps (preset)");
DEFINE_double(base_outlier_ratio, 0.0, "outlier ratio of the N and noise sweeps (preset)");
DEFINE_bool(product_grid, false, "run every combination of the three lists instead of three 1-D sweeps");
DEFINE_int32(trials, 4, "trials per cell (preset)");
DEFINE_int32(threads, 0, "worker threads (0: hardware concurrency)");
DEFINE_double(time_limit_ms, 500, "time limit per method call in ms of CPU time, <= 0 for none (preset); a call "
              "that ignores it is abandoned at 2x the limit + 50 ms of CPU time");
DEFINE_int32(ransac_max_iterations, 100, "RANSAC iteration cap (preset)");
DEFINE_double(ransac_confidence, 0.99, "RANSAC confidence");
DEFINE_double(inlier_threshold_px, 1.0, "RANSAC inlier threshold floor (px)");
DEFINE_double(inlier_threshold_sigmas, 3.0, "RANSAC inlier threshold in noise sigmas (max with the floor)");
DEFINE_double(focal_px, 800.0, "focal length converting pixel noise to angles (noise_rad = px / f)");
DEFINE_double(min_rotation_deg, 0.0, "smallest rotation angle of the relative pose");
DEFINE_double(max_rotation_deg, 40.0, "largest rotation angle of the relative pose");
DEFINE_double(min_translation, 0.5, "smallest |t| (scene depths are 4-9)");
DEFINE_double(max_translation, 1.5, "largest |t|");
DEFINE_bool(random_local_frames, true, "express the rays in random local frames (not the canonical ones)");
DEFINE_uint64(seed, 0, "base seed mixed into every trial seed");
DEFINE_double(success_rot_deg, 1.0, "success: rotation error below this (deg)");
DEFINE_double(success_trans_deg, 5.0, "success: translation direction error below this (deg; central-finite)");
DEFINE_double(success_trans_rel, 0.1, "success: relative translation error below this (other classes)");
DEFINE_string(out, "bench_out", "output directory (created if missing)");
DEFINE_bool(trials_csv, true, "also write trials.csv (one row per method and trial)");
DEFINE_bool(list, false, "list the families and methods and exit");

namespace ncsfm {
namespace bench {
namespace {

bool IsSet(const char* flag) { return !gflags::GetCommandLineFlagInfoOrDie(flag).is_default; }

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    const size_t b = item.find_first_not_of(" \t"), e = item.find_last_not_of(" \t");
    if (b != std::string::npos) items.push_back(item.substr(b, e - b + 1));
  }
  return items;
}

template <typename T>
bool ParseNumbers(const std::string& flag, const std::string& text, std::vector<T>* values, std::string* error) {
  values->clear();
  for (const std::string& item : SplitList(text)) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (end == item.c_str() || *end != '\0') {
      *error = "--" + flag + ": '" + item + "' is not a number";
      return false;
    }
    values->push_back(static_cast<T>(v));
  }
  if (values->empty()) {
    *error = "--" + flag + " is empty";
    return false;
  }
  return true;
}

// Sweep values of a preset; flags given on the command line override them.
struct Preset {
  std::string n, noise_px, outlier_ratio;
  int base_n;
  double base_noise_px, base_outlier_ratio;
  int trials;
  double time_limit_ms;
  int ransac_max_iterations;
  bool product_grid = false;
  std::string families = "all";  // used unless --families is given
  std::string methods = "all";    // used unless --methods is given
};

// The robust preset (issue 5): ncsfm's robust pipeline (with and without refinement) against OpenGV's RANSAC with
// each minimal/linear solver followed by optimize_nonlinear, on the product grid below. RANSAC is capped at
// 10,000 samples (about 1 s for ncsfm's 17-ray samples at 50% outliers) so that every call ends within the CPU
// budget of 1 s instead of being abandoned.
constexpr const char* kRobustFamilies = "rig,random-rays,stereo-bar,planar-stereo,x-slit,pushbroom,pinhole";
constexpr const char* kRobustMethods =
    "ncsfm_ransac,ncsfm_refined,opengv_ransac_6pt_nl,opengv_ransac_ge_nl,opengv_ransac_17pt_nl";

bool GetPreset(const std::string& name, Preset* preset, std::string* error) {
  if (name == "quick") {
    // 17 families x 7 cells x 4 trials: 212 s of CPU (README.md), i.e. under 2 min on 2 cores.
    *preset = {"30,100,300", "0,0.5,2", "0,0.25,0.5", 100, 0.5, 0.0, 4, 500.0, 100};
  } else if (name == "full") {
    // Every family on every axis: 1336 s of CPU (about 11 min on 2 free cores; 47 min of wall time on the
    // shared machine at a load of 10-12, README.md). The first full grid (N 20..1000 x 7, noise x 6, outliers x 6, 50 trials, RANSAC cap 1000,
    // 2 s per call) was estimated at 8 or more hours of CPU with 17 families.
    *preset = {"20,50,100,300,1000", "0,0.5,1,2,4", "0,0.1,0.25,0.5", 100, 0.5, 0.0, 8, 1000.0, 200};
  } else if (name == "robust") {
    *preset = {"100,1000", "1", "0,0.5", 100, 1.0, 0.0, 5, 1000.0, 10000, true, kRobustFamilies, kRobustMethods};
  } else if (name == "none") {
    *preset = {FLAGS_n, FLAGS_noise_px, FLAGS_outlier_ratio, FLAGS_base_n, FLAGS_base_noise_px,
               FLAGS_base_outlier_ratio, FLAGS_trials, FLAGS_time_limit_ms, FLAGS_ransac_max_iterations};
  } else {
    *error = "--preset must be quick, full, robust or none";
    return false;
  }
  if (IsSet("n")) preset->n = FLAGS_n;
  if (IsSet("noise_px")) preset->noise_px = FLAGS_noise_px;
  if (IsSet("outlier_ratio")) preset->outlier_ratio = FLAGS_outlier_ratio;
  if (IsSet("base_n")) preset->base_n = FLAGS_base_n;
  if (IsSet("base_noise_px")) preset->base_noise_px = FLAGS_base_noise_px;
  if (IsSet("base_outlier_ratio")) preset->base_outlier_ratio = FLAGS_base_outlier_ratio;
  if (IsSet("trials")) preset->trials = FLAGS_trials;
  if (IsSet("time_limit_ms")) preset->time_limit_ms = FLAGS_time_limit_ms;
  if (IsSet("ransac_max_iterations")) preset->ransac_max_iterations = FLAGS_ransac_max_iterations;
  if (IsSet("product_grid")) preset->product_grid = FLAGS_product_grid;
  if (IsSet("families")) preset->families = FLAGS_families;
  if (IsSet("methods")) preset->methods = FLAGS_methods;
  return true;
}

bool BuildConfig(SweepConfig* config, std::string* error) {
  Preset preset;
  if (!GetPreset(FLAGS_preset, &preset, error)) return false;
  config->families.clear();
  if (preset.families == "all") {
    config->families = AllFamilies();
  } else {
    for (const std::string& name : SplitList(preset.families)) {
      const std::optional<Family> family = FamilyFromName(name);
      if (!family) {
        const std::optional<std::string> excluded = ExcludedFamilyReason(name);
        *error = excluded ? "family '" + name + "' is not benchmarked: " + *excluded
                          : "unknown family '" + name + "' (see --list)";
        return false;
      }
      config->families.push_back(*family);
    }
  }
  const std::vector<std::string> method_names =
      preset.methods == "all" ? AllMethodNames() : SplitList(preset.methods);
  if (!SelectMethods(method_names, &config->methods, error)) return false;
  if (!ParseNumbers("n", preset.n, &config->num_correspondences, error) ||
      !ParseNumbers("noise_px", preset.noise_px, &config->noise_px, error) ||
      !ParseNumbers("outlier_ratio", preset.outlier_ratio, &config->outlier_ratios, error)) {
    return false;
  }
  config->base_n = preset.base_n;
  config->base_noise_px = preset.base_noise_px;
  config->base_outlier_ratio = preset.base_outlier_ratio;
  config->product_grid = preset.product_grid;
  config->trials = preset.trials;
  config->threads = FLAGS_threads > 0 ? FLAGS_threads : std::max(1u, std::thread::hardware_concurrency());
  config->time_limit_ms = preset.time_limit_ms;
  config->seed = FLAGS_seed;
  config->scene.focal_px = FLAGS_focal_px;
  config->scene.min_rotation_rad = FLAGS_min_rotation_deg * M_PI / 180.0;
  config->scene.max_rotation_rad = FLAGS_max_rotation_deg * M_PI / 180.0;
  config->scene.min_translation = FLAGS_min_translation;
  config->scene.max_translation = FLAGS_max_translation;
  config->scene.random_local_frames = FLAGS_random_local_frames;
  config->thresholds.max_rotation_deg = FLAGS_success_rot_deg;
  config->thresholds.max_translation_dir_deg = FLAGS_success_trans_deg;
  config->thresholds.max_translation_rel = FLAGS_success_trans_rel;
  config->inlier_threshold_px = FLAGS_inlier_threshold_px;
  config->inlier_threshold_sigmas = FLAGS_inlier_threshold_sigmas;
  config->ransac_max_iterations = preset.ransac_max_iterations;
  config->ransac_confidence = FLAGS_ransac_confidence;
  return config->IsValid(error);
}

bool WriteFile(const std::filesystem::path& path, const std::string& content, std::string* error) {
  std::ofstream file(path, std::ios::binary);
  file << content;
  file.close();
  if (!file) {
    *error = "cannot write " + path.string();
    return false;
  }
  return true;
}

// --preset=robust_matrix: the full robust test matrix; writes robust_matrix.md in --out and prints it.
int RunRobustMatrixPreset(const std::string& command_line) {
  RobustMatrixConfig config;
  std::string error;
  if (IsSet("families")) {
    config.families.clear();
    for (const std::string& name : SplitList(FLAGS_families)) {
      RobustFamily f;
      if (!RobustFamilyFromName(name, &f)) {
        std::fprintf(stderr, "ncsfm_bench: unknown robust-matrix family '%s'\n", name.c_str());
        return 2;
      }
      config.families.push_back(f);
    }
  }
  if ((IsSet("n") && !ParseNumbers("n", FLAGS_n, &config.num_correspondences, &error)) ||
      (IsSet("outlier_ratio") && !ParseNumbers("outlier_ratio", FLAGS_outlier_ratio, &config.outlier_ratios, &error))) {
    std::fprintf(stderr, "ncsfm_bench: %s\n", error.c_str());
    return 2;
  }
  if (IsSet("trials")) config.trials = FLAGS_trials;
  if (IsSet("ransac_max_iterations")) config.ransac_max_iterations = FLAGS_ransac_max_iterations;
  config.threads = FLAGS_threads > 0 ? FLAGS_threads : std::max(1u, std::thread::hardware_concurrency());
  if (config.trials < 1 || config.ransac_max_iterations < 1) {
    std::fprintf(stderr, "ncsfm_bench: --trials and --ransac_max_iterations must be >= 1\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  std::vector<RobustMatrixCell> cells;
  if (!RunRobustMatrix(config, &cells, &error)) {
    std::fprintf(stderr, "ncsfm_bench: %s\n", error.c_str());
    return 1;
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  char header[256];
  std::snprintf(header, sizeof(header),
                "%zu cells x %d trials on %d threads, wall time %.1f s, RANSAC cap %d samples\n\n",
                cells.size(), config.trials, config.threads, seconds, config.ransac_max_iterations);
  const std::string md = "Command: `" + command_line + "`\n\n" + header + FormatRobustMatrix(cells);
  const std::filesystem::path out(FLAGS_out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !WriteFile(out / "robust_matrix.md", md, &error)) {
    std::fprintf(stderr, "ncsfm_bench: cannot write %s/robust_matrix.md\n", out.string().c_str());
    return 1;
  }
  std::printf("%s", md.c_str());
  return 0;
}

int Run(int argc, char** argv) {
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  gflags::SetUsageMessage("synthetic relative-pose benchmark: ncsfm_bench --preset=quick --out=DIR");
  gflags::ParseCommandLineFlags(&argc, &argv, true);
  if (FLAGS_list) {
    std::printf("families:");
    for (Family f : AllFamilies()) std::printf(" %s", FamilyName(f));
    std::printf("\nmethods:");
    for (const std::string& m : AllMethodNames()) std::printf(" %s", m.c_str());
    std::printf("\n");
    return 0;
  }
  if (FLAGS_preset == "robust_matrix") return RunRobustMatrixPreset(command_line);
  SweepConfig config;
  std::string error;
  if (!BuildConfig(&config, &error)) {
    std::fprintf(stderr, "ncsfm_bench: %s\n", error.c_str());
    return 2;
  }
  const std::filesystem::path out(FLAGS_out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec) {
    std::fprintf(stderr, "ncsfm_bench: cannot create %s: %s\n", out.string().c_str(), ec.message().c_str());
    return 1;
  }
  const int64_t num_cells = static_cast<int64_t>(MakeCells(config).size());
  std::fprintf(stderr, "ncsfm_bench: %lld cells x %d trials x %zu methods on %d threads -> %s\n",
               static_cast<long long>(num_cells), config.trials, config.methods.size(), config.threads,
               out.string().c_str());

  ProgressReporter progress(stderr, isatty(fileno(stderr)) != 0);
  SweepResult result;
  const bool ok = RunSweep(
      config, [&](int64_t done, int64_t total) { progress.Update(done, total); }, &result, &error);
  progress.Finish(num_cells * config.trials, num_cells * config.trials);
  if (!ok) {
    std::fprintf(stderr, "ncsfm_bench: %s\n", error.c_str());
    return 1;
  }

  const std::vector<NamedPlot> plots = MakeStandardPlots(config, result);
  ReportContext context;
  context.header_lines.push_back("Command: `" + command_line + "`");
  char line[256];
  std::snprintf(line, sizeof(line), "%lld cells, %zu methods, %d threads, wall time %.1f s, time limit %g ms of CPU per call",
                static_cast<long long>(num_cells), config.methods.size(), config.threads, result.wall_time_s,
                config.time_limit_ms);
  context.header_lines.push_back(line);
  for (const NamedPlot& p : plots) context.plot_files.push_back(p.file_name);

  bool written = WriteFile(out / "results.csv", FormatResultsCsv(result.results), &error) &&
                 WriteFile(out / "report.md", FormatMarkdownReport(config, result, context), &error);
  if (written && FLAGS_trials_csv) written = WriteFile(out / "trials.csv", FormatTrialsCsv(config, result), &error);
  for (const NamedPlot& p : plots) {
    if (!written) break;
    written = WriteFile(out / p.file_name, RenderSvg(p.spec), &error);
  }
  if (!written) {
    std::fprintf(stderr, "ncsfm_bench: %s\n", error.c_str());
    return 1;
  }
  std::printf("ncsfm_bench: %zu rows in %s/results.csv, report.md, %zu plots; %.1f s\n", result.results.size(),
              out.string().c_str(), plots.size(), result.wall_time_s);
  return 0;
}

}  // namespace
}  // namespace bench
}  // namespace ncsfm

int main(int argc, char** argv) {
  const int code = ncsfm::bench::Run(argc, argv);
  // Calls abandoned at the time limit may still be running on detached threads; give them a moment, and if
  // they are still busy, exit without running static destructors under their feet.
  if (!ncsfm::bench::WaitForAbandonedCalls(5000.0)) {
    std::fprintf(stderr, "ncsfm_bench: %d abandoned call(s) still running; exiting\n",
                 ncsfm::bench::NumRunningAbandonedCalls());
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(code);
  }
  return code;
}
