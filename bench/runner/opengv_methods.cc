#include "bench/runner/opengv_methods.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <limits>
#include <mutex>
#include <random>

#include <opengv/relative_pose/methods.hpp>
#include <opengv/sac/Ransac.hpp>
#include <opengv/sac_problems/relative_pose/NoncentralRelativePoseSacProblem.hpp>

#include "bench/runner/opengv_adapter.h"

namespace ncsfm {
namespace bench {
namespace {

using opengv::sac_problems::relative_pose::NoncentralRelativePoseSacProblem;

// OpenGV's generalised eigensolver (modules::ge_main2) restarts from random perturbations drawn with the
// global rand() when it lands in the wrong minimum near the identity. To keep every call a deterministic
// function of its seed whatever the thread count, each ge() call holds this lock and reseeds rand() first.
// The lock is held for one ge() call only (well under a millisecond), never for a whole RANSAC.
std::mutex& GlobalRandMutex() {
  static std::mutex* mutex = new std::mutex;
  return *mutex;
}

// ge() on the given correspondences with rand() seeded from `seed`.
void SeededGe(const opengv::relative_pose::RelativeAdapterBase& adapter, const std::vector<int>& indices,
              unsigned seed, opengv::geOutput_t* output) {
  std::lock_guard<std::mutex> lock(GlobalRandMutex());
  std::srand(seed);
  opengv::relative_pose::ge(adapter, indices, *output);
}

unsigned Seed32(uint64_t seed) { return static_cast<unsigned>(seed ^ (seed >> 32)); }

std::vector<int> FirstIndices(int n) {
  std::vector<int> indices(n);
  for (int i = 0; i < n; ++i) indices[i] = i;
  return indices;
}

// NoncentralRelativePoseSacProblem with a seeded sampler, seeded ge() restarts and a cooperative CPU-time limit.
class SeededSacProblem : public NoncentralRelativePoseSacProblem {
 public:
  SeededSacProblem(adapter_t& adapter, algorithm_t algorithm, uint64_t seed, double cpu_time_limit_us)
      : NoncentralRelativePoseSacProblem(adapter, algorithm, /*asCentral=*/false, /*randomSeed=*/false),
        algorithm_(algorithm),
        seed_(seed),
        budget_(cpu_time_limit_us) {
    // The base class binds a copy of its engine at construction; replace the bound generator itself.
    std::seed_seq seq{static_cast<uint32_t>(seed), static_cast<uint32_t>(seed >> 32)};
    std::mt19937 engine(seq);
    rng_gen_ = std::make_shared<std::function<int()>>(
        std::bind(std::uniform_int_distribution<>(0, std::numeric_limits<int>::max()), engine));
  }

  bool computeModelCoefficients(const std::vector<int>& indices, model_t& model) const override {
    if (budget_.Exceeded()) {
      timed_out_ = true;
      return false;  // OpenGV counts a skipped sample; its loop ends after 10 x max_iterations of them
    }
    if (algorithm_ != GE) return NoncentralRelativePoseSacProblem::computeModelCoefficients(indices, model);
    opengv::geOutput_t output;
    SeededGe(_adapter, indices, Seed32(seed_ + 0x9E3779B97F4A7C15ULL * ++num_fits_), &output);
    model.leftCols<3>() = output.rotation;
    model.col(3) = output.translation.head<3>();
    return true;
  }

  bool timed_out() const { return timed_out_; }

 private:
  algorithm_t algorithm_;
  uint64_t seed_;
  CpuBudget budget_;
  mutable bool timed_out_ = false;
  mutable uint64_t num_fits_ = 0;
};

enum class Solver { k17pt, k6pt, kGe, kNonlinear };

struct Config {
  std::string name;
  Solver solver;
  bool ransac;
  bool refine;  // RANSAC + OpenGV's optimizeModelCoefficients
};

int MinimalCount(Solver solver) {
  switch (solver) {
    case Solver::k17pt:
    case Solver::kNonlinear: return 17;
    case Solver::k6pt: return 9;  // 6 for the solver, 3 to pick a solution in RANSAC; 9 keeps both paths valid
    case Solver::kGe: return 6;
  }
  return 17;
}

class OpenGVMethod : public Method {
 public:
  explicit OpenGVMethod(Config config) : config_(std::move(config)) {}
  std::string name() const override { return config_.name; }

  bool Solve(const Problem& problem, MethodOutput* output) const override {
    const int n = static_cast<int>(std::min(problem.rays1.size(), problem.rays2.size()));
    if (n < MinimalCount(config_.solver)) {
      output->message = "too few correspondences";
      return false;
    }
    internal::OpenGVRays rays(problem.rays1, problem.rays2);
    return config_.ransac ? SolveRansac(problem, &rays, output) : SolveDirect(problem, &rays, output);
  }

 private:
  bool Push(const opengv::transformation_t& transformation, MethodOutput* output) const {
    Rigid3d pose;
    if (!internal::PoseFromOpenGV(transformation, &pose)) return false;
    output->cam2_from_cam1.push_back(pose);
    return true;
  }

  bool SolveDirect(const Problem& problem, internal::OpenGVRays* rays, MethodOutput* output) const {
    auto& adapter = rays->adapter();
    const std::vector<int> all = FirstIndices(rays->size());
    switch (config_.solver) {
      case Solver::k17pt:
        Push(opengv::relative_pose::seventeenpt(adapter), output);
        break;
      case Solver::kNonlinear: {
        Rigid3d start;
        if (!internal::PoseFromOpenGV(opengv::relative_pose::seventeenpt(adapter), &start)) break;
        rays->SetPose(start);
        Push(opengv::relative_pose::optimize_nonlinear(adapter), output);
        break;
      }
      case Solver::kGe: {
        opengv::geOutput_t ge_output;
        SeededGe(adapter, all, Seed32(problem.options.seed), &ge_output);
        opengv::transformation_t transformation;
        transformation << ge_output.rotation, ge_output.translation.head<3>();
        Push(transformation, output);
        break;
      }
      case Solver::k6pt: {
        const opengv::rotations_t rotations = opengv::relative_pose::sixpt(adapter, FirstIndices(6));
        for (const opengv::rotation_t& r12 : rotations) {
          Eigen::Vector3d t12;
          if (!r12.allFinite() || !internal::TranslationGivenRotation(problem.rays1, problem.rays2, r12, &t12)) {
            continue;
          }
          opengv::transformation_t transformation;
          transformation << r12, t12;
          Push(transformation, output);
        }
        break;
      }
    }
    if (output->cam2_from_cam1.empty()) {
      output->message = "no finite solution";
      return false;
    }
    return true;
  }

  bool SolveRansac(const Problem& problem, internal::OpenGVRays* rays, MethodOutput* output) const {
    NoncentralRelativePoseSacProblem::algorithm_t algorithm = NoncentralRelativePoseSacProblem::SEVENTEENPT;
    if (config_.solver == Solver::k6pt) algorithm = NoncentralRelativePoseSacProblem::SIXPT;
    if (config_.solver == Solver::kGe) algorithm = NoncentralRelativePoseSacProblem::GE;
    const MethodOptions& options = problem.options;
    // A defined starting state; OpenGV's scoring overwrites the adapter's pose per correspondence.
    rays->SetPose(Rigid3d::Identity());
    auto sac_problem =
        std::make_shared<SeededSacProblem>(rays->adapter(), algorithm, options.seed, options.cpu_time_limit_us);
    opengv::sac::Ransac<SeededSacProblem> ransac;
    ransac.sac_model_ = sac_problem;
    ransac.threshold_ = 2.0 * (1.0 - std::cos(options.inlier_threshold_rad));
    ransac.max_iterations_ = options.ransac_max_iterations;
    ransac.probability_ = options.ransac_confidence;
    const bool found = ransac.computeModel();
    output->num_iterations = ransac.iterations_;
    if (sac_problem->timed_out()) {
      output->timed_out = true;
      output->message = "RANSAC stopped at the time limit";
      return false;
    }
    if (!found) {
      output->message = "RANSAC found no model";
      return false;
    }
    output->num_inliers = static_cast<int>(ransac.inliers_.size());
    opengv::transformation_t model = ransac.model_coefficients_;
    if (config_.refine) {
      opengv::transformation_t refined;
      sac_problem->optimizeModelCoefficients(ransac.inliers_, model, refined);
      model = refined;
    }
    if (!Push(model, output)) {
      output->message = "non-finite model";
      return false;
    }
    return true;
  }

  Config config_;
};

}  // namespace

void AppendOpenGVMethods(std::vector<std::shared_ptr<const Method>>* methods) {
  const Config configs[] = {
      {"opengv_17pt", Solver::k17pt, false, false},
      {"opengv_6pt", Solver::k6pt, false, false},
      {"opengv_ge", Solver::kGe, false, false},
      {"opengv_nonlinear", Solver::kNonlinear, false, false},
      {"opengv_ransac_17pt", Solver::k17pt, true, false},
      {"opengv_ransac_6pt", Solver::k6pt, true, false},
      {"opengv_ransac_ge", Solver::kGe, true, false},
      {"opengv_ransac_17pt_nl", Solver::k17pt, true, true},
      {"opengv_ransac_6pt_nl", Solver::k6pt, true, true},
      {"opengv_ransac_ge_nl", Solver::kGe, true, true},
  };
  for (const Config& c : configs) methods->push_back(std::make_shared<OpenGVMethod>(c));
}

}  // namespace bench
}  // namespace ncsfm
