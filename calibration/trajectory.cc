// Copyright 2026 The headeye Authors.
// SPDX-License-Identifier: Apache-2.0
//
// The trajectory fit (trajectory.h).

#include "headeye/calibration/trajectory.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <utility>

#include "absl/strings/str_cat.h"
#include "ceres/ceres.h"
#include "headeye/model/numbers.h"

namespace headeye::calibration {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The shortest part duration the fit may reach, seconds: a part of zero
// duration is a step (model-spec D5), which has no derivative.
constexpr double kMinDurationS = 1e-4;

inline double Scalar(double x) { return x; }
template <typename T>
double Scalar(const T& x) {
  return x.a;
}

// P(t; t0, d, a, b) of model-spec section 4: 0 before the part, g(u) in it,
// 1 after.
template <typename T>
T Part(double t, const T& t0, const T& d, const T& a, const T& b) {
  const T u = (t - t0) / d;
  if (Scalar(u) <= 0.0) return T(0.0);
  if (Scalar(u) >= 1.0) return T(1.0);
  return exp(a * (u - 1.0) + b * log(sin((kPi / 2.0) * u)));
}

// One trial's samples, mirrored to the positive side (times as recorded,
// angles times sign(X)).
struct Samples {
  std::vector<double> time_s;
  std::vector<double> angle_deg;
};

// Eye parameter block: z = ln(saccade_latest_s - t_E2) (t_E2 in seconds),
// T^E_2, T^E_3 (seconds), theta^E_2, theta^E_3, offset (degrees). The
// saccade's shape rises like (t - t_E2)^b^E_2 at its start, which for the
// paper's b^E_2 = 0.07 is a jump within microseconds; the first sample after
// the start sees it as e^(b z), smooth in z, where it is not in t_E2. Shape
// block: a^E_2, b^E_2, a^E_3, b^E_3.
constexpr int kEyeBlock = 6;
constexpr int kEyeShapes = 4;
// Head parameter block: t_H2, T^H_2 (seconds), theta^H_2, offset (degrees).
// Shape block: a^H_2, b^H_2.
constexpr int kHeadBlock = 4;
constexpr int kHeadShapes = 2;

template <typename T>
T SaccadeStart(double latest, const T& z) {
  return latest - exp(z);
}

struct EyeResidual {
  const Samples* samples;
  double saccade_latest_s;
  template <typename T>
  bool operator()(const T* const p, const T* const shape, T* r) const {
    const T start = SaccadeStart(saccade_latest_s, p[0]);
    const T vor_start = start + p[1];
    for (size_t i = 0; i < samples->time_s.size(); ++i) {
      const double t = samples->time_s[i];
      r[i] = p[5] + p[3] * Part(t, start, p[1], shape[0], shape[1]) -
             p[4] * Part(t, vor_start, p[2], shape[2], shape[3]) -
             samples->angle_deg[i];
    }
    return true;
  }
};

struct HeadResidual {
  const Samples* samples;
  template <typename T>
  bool operator()(const T* const p, const T* const shape, T* r) const {
    for (size_t i = 0; i < samples->time_s.size(); ++i) {
      const double t = samples->time_s[i];
      r[i] = p[3] + p[2] * Part(t, p[0], p[1], shape[0], shape[1]) -
             samples->angle_deg[i];
    }
    return true;
  }
};

ceres::Solver::Options SolverOptions(int max_iterations, bool schur) {
  ceres::Solver::Options options;
  options.linear_solver_type = schur ? ceres::DENSE_SCHUR : ceres::DENSE_QR;
  options.max_num_iterations = max_iterations;
  options.function_tolerance = 1e-12;
  options.gradient_tolerance = 1e-12;
  options.parameter_tolerance = 1e-10;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.num_threads = 1;
  return options;
}

void BoundShape(ceres::Problem* problem, double* shape, int parts) {
  for (int k = 0; k < parts; ++k) {
    problem->SetParameterLowerBound(shape, 2 * k, -100.0);
    problem->SetParameterUpperBound(shape, 2 * k, 100.0);
    problem->SetParameterLowerBound(shape, 2 * k + 1, 1e-3);
    problem->SetParameterUpperBound(shape, 2 * k + 1, 100.0);
  }
}

// One used trial's data and parameters.
struct TrialFit {
  size_t index = 0;  // In trials / recordings.
  Samples eye;
  Samples head;
  double eye_params[kEyeBlock] = {};
  // Bounds of the saccade's start, seconds.
  double saccade_earliest_s = 0.0;
  double saccade_latest_s = 0.0;
  // The longest a part may last, seconds: the span of the signal's samples
  // (a part longer than the recording is not measured by it).
  double eye_span_s = 0.0;
  double head_span_s = 0.0;
  double head_params[kHeadBlock] = {};
};

ceres::CostFunction* EyeCost(const Samples& s, double saccade_latest_s) {
  return new ceres::AutoDiffCostFunction<EyeResidual, ceres::DYNAMIC, kEyeBlock,
                                         kEyeShapes>(
      new EyeResidual{&s, saccade_latest_s}, static_cast<int>(s.time_s.size()));
}

ceres::CostFunction* HeadCost(const Samples& s) {
  return new ceres::AutoDiffCostFunction<HeadResidual, ceres::DYNAMIC,
                                         kHeadBlock, kHeadShapes>(
      new HeadResidual{&s}, static_cast<int>(s.time_s.size()));
}

// The least time from the saccade's start to the sample after it, seconds.
constexpr double kMinLeadS = 1e-6;

void BoundEye(ceres::Problem* problem, double* p, double earliest,
              double latest, double span) {
  problem->SetParameterLowerBound(p, 0, std::log(kMinLeadS));
  problem->SetParameterUpperBound(
      p, 0, std::log(std::max(latest - earliest, 2.0 * kMinLeadS)));
  problem->SetParameterLowerBound(p, 1, kMinDurationS);
  problem->SetParameterLowerBound(p, 2, kMinDurationS);
  problem->SetParameterUpperBound(p, 1, std::max(span, 2 * kMinDurationS));
  problem->SetParameterUpperBound(p, 2, std::max(span, 2 * kMinDurationS));
}

void BoundHead(ceres::Problem* problem, double* p, double span) {
  problem->SetParameterLowerBound(p, 0, 0.0);
  problem->SetParameterLowerBound(p, 1, kMinDurationS);
  problem->SetParameterUpperBound(p, 1, std::max(span, 2 * kMinDurationS));
}

absl::Status Solve(const ceres::Solver::Options& options,
                   ceres::Problem* problem, const char* what,
                   double* final_cost) {
  ceres::Solver::Summary summary;
  ceres::Solve(options, problem, &summary);
  if (!summary.IsSolutionUsable()) {
    return absl::FailedPreconditionError(absl::StrCat(
        "the ", what, " trajectory fit failed: ", summary.message));
  }
  *final_cost = summary.final_cost;
  return absl::OkStatus();
}

// Fits each trial alone with the shapes held: a trial whose step must be
// small does not hold back the others, as it would in the joint problem's
// one trust region.
absl::Status FitEach(std::vector<TrialFit>& fits, bool eye, double* shape,
                     int max_iterations) {
  for (TrialFit& f : fits) {
    const Samples& s = eye ? f.eye : f.head;
    double* p = eye ? f.eye_params : f.head_params;
    ceres::Problem problem;
    problem.AddResidualBlock(eye ? EyeCost(s, f.saccade_latest_s) : HeadCost(s),
                             nullptr, p, shape);
    problem.SetParameterBlockConstant(shape);
    if (eye) {
      BoundEye(&problem, p, f.saccade_earliest_s, f.saccade_latest_s,
               f.eye_span_s);
    } else {
      BoundHead(&problem, p, f.head_span_s);
    }
    double cost = 0.0;
    if (absl::Status st = Solve(SolverOptions(max_iterations, false), &problem,
                                eye ? "eye" : "head", &cost);
        !st.ok()) {
      return st;
    }
  }
  return absl::OkStatus();
}

// The shared fit of one signal (eye or head) over all trials: trial blocks
// eliminated first (Schur), the shape block last.
template <int kBlock, int kShapes>
absl::Status FitShared(std::vector<TrialFit>& fits, bool eye, double* shape,
                       int max_iterations, double* rms) {
  if (absl::Status s = FitEach(fits, eye, shape, max_iterations); !s.ok()) {
    return s;
  }
  ceres::Problem problem;
  auto ordering = std::make_shared<ceres::ParameterBlockOrdering>();
  size_t residuals = 0;
  for (TrialFit& f : fits) {
    const Samples& s = eye ? f.eye : f.head;
    double* p = eye ? f.eye_params : f.head_params;
    problem.AddResidualBlock(eye ? EyeCost(s, f.saccade_latest_s) : HeadCost(s),
                             nullptr, p, shape);
    if (eye) {
      BoundEye(&problem, p, f.saccade_earliest_s, f.saccade_latest_s,
               f.eye_span_s);
    } else {
      BoundHead(&problem, p, f.head_span_s);
    }
    ordering->AddElementToGroup(p, 0);
    residuals += s.time_s.size();
  }
  BoundShape(&problem, shape, kShapes / 2);
  ordering->AddElementToGroup(shape, 1);
  ceres::Solver::Options options = SolverOptions(max_iterations, true);
  options.linear_solver_ordering = ordering;
  double cost = 0.0;
  if (absl::Status s = Solve(options, &problem, eye ? "eye" : "head", &cost);
      !s.ok()) {
    return s;
  }
  *rms = residuals > 0 ? std::sqrt(2.0 * cost / residuals) : 0.0;
  return absl::OkStatus();
}

// Refits one part's shape of one trial with everything else held: the
// per-trial shape constants of the report.
absl::StatusOr<ShapeFit> RefitShape(const Samples& s, bool eye,
                                    const double* params,
                                    double saccade_latest_s,
                                    const double* shared, int part,
                                    int max_iterations) {
  const int block = eye ? kEyeBlock : kHeadBlock;
  const int shapes = eye ? kEyeShapes : kHeadShapes;
  std::vector<double> p(params, params + block);
  std::vector<double> shape(shared, shared + shapes);
  ceres::Problem problem;
  problem.AddResidualBlock(eye ? EyeCost(s, saccade_latest_s) : HeadCost(s),
                           nullptr, p.data(), shape.data());
  problem.SetParameterBlockConstant(p.data());
  BoundShape(&problem, shape.data(), shapes / 2);
  // Only this part's two constants move.
  std::vector<int> held;
  for (int k = 0; k < shapes; ++k) {
    if (k / 2 != part) held.push_back(k);
  }
  if (!held.empty()) {
    problem.SetManifold(shape.data(), new ceres::SubsetManifold(shapes, held));
  }
  double cost = 0.0;
  if (absl::Status st = Solve(SolverOptions(max_iterations, false), &problem,
                              eye ? "eye" : "head", &cost);
      !st.ok()) {
    return st;
  }
  // The part's interval, its amplitude and where it starts from.
  double start, duration, amplitude, base;
  if (!eye) {
    start = p[0], duration = p[1], amplitude = p[2], base = p[3];
  } else if (part == 0) {
    start = SaccadeStart(saccade_latest_s, p[0]), duration = p[1],
    amplitude = p[3], base = p[5];
  } else {
    start = SaccadeStart(saccade_latest_s, p[0]) + p[1], duration = p[2],
    amplitude = -p[4], base = p[5] + p[3];
  }
  ShapeFit fit;
  fit.shape = {shape[2 * part], shape[2 * part + 1]};
  double squares = 0.0;
  for (size_t i = 0; i < s.time_s.size(); ++i) {
    const double u = (s.time_s[i] - start) / duration;
    if (!(u > 0.0 && u < 1.0)) continue;
    ++fit.samples;
    const double y = (s.angle_deg[i] - base) / amplitude;
    const double g =
        Part(s.time_s[i], start, duration, fit.shape.a, fit.shape.b);
    squares += (g - y) * (g - y);
  }
  fit.rms_error = fit.samples > 0 ? std::sqrt(squares / fit.samples) : 0.0;
  return fit;
}

double Sign(double v) { return v > 0 ? 1.0 : (v < 0 ? -1.0 : 0.0); }

}  // namespace

absl::StatusOr<TrajectoryShapes> FitTrajectories(
    const Recordings& recordings, const CalibrationOptions& options,
    std::vector<TrialAnalysis>* trials) {
  std::vector<TrialFit> fits;
  double eye_shape[kEyeShapes] = {0.0, 0.0, 0.0, 0.0};
  double head_shape[kHeadShapes] = {0.0, 0.0};
  for (size_t i = 0; i < trials->size(); ++i) {
    const TrialAnalysis& t = (*trials)[i];
    if (!t.used) continue;
    const TrialRecording& rec = recordings.trials[i];
    const double s = Sign(t.info.angle_deg);
    TrialFit& f = fits.emplace_back();
    f.index = i;
    for (const EyeSample& e : rec.eye) {
      if (!e.valid) continue;
      f.eye.time_s.push_back(e.time_s);
      f.eye.angle_deg.push_back(
          s * EyeAngleFromPixels(e.x_px, options.image_width_px,
                                 options.angle_of_view_deg));
    }
    absl::StatusOr<Signal> head = HeadSignal(rec.head);
    if (!head.ok()) return head.status();  // AnalyzeTrial read it already.
    f.head.time_s = head->time_s;
    f.head.angle_deg = head->angle_deg;
    for (double& a : f.head.angle_deg) a *= s;
    f.eye_span_s =
        f.eye.time_s.empty() ? 0.0 : f.eye.time_s.back() - f.eye.time_s.front();
    f.head_span_s = f.head.time_s.back() - f.head.time_s.front();

    // The saccade starts after the last still sample t_E2 and by the next
    // valid sample, which has moved. The paper's saccade jumps by a third
    // of its angle within microseconds of its start, so the fit cannot see
    // across a sample: the start is held between those two valid samples
    // (a blink there widens the interval) and starts in the middle.
    f.saccade_earliest_s = 0.0;
    f.saccade_latest_s = t.t_e2_s;
    for (const EyeSample& e : rec.eye) {
      if (!e.valid) continue;
      if (e.time_s <= t.t_e2_s) {
        f.saccade_earliest_s = std::max(0.0, e.time_s);
      } else {
        f.saccade_latest_s = e.time_s;
        break;
      }
    }
    if (!(f.saccade_latest_s > f.saccade_earliest_s)) {
      f.saccade_latest_s = f.saccade_earliest_s + kMinDurationS;
    }
    const double fps = options.table_fps;
    const double t2 = (f.saccade_earliest_s + f.saccade_latest_s) / 2.0;
    f.eye_params[0] = std::log(f.saccade_latest_s - t2);
    f.eye_params[1] = std::max(kMinDurationS, t.t_e3_s - t2);
    f.eye_params[2] = std::max(kMinDurationS, t.t_e4_s - t.t_e3_s);
    f.eye_params[3] = t.parameters.eye_saccade_angle;
    f.eye_params[4] = t.parameters.eye_vor_angle;
    f.eye_params[5] = 0.0;
    f.head_params[0] = std::max(0.0, t.t_h2_s);
    f.head_params[1] =
        std::max(kMinDurationS, t.parameters.head_movement_duration / fps);
    f.head_params[2] = t.parameters.head_movement_angle;
    f.head_params[3] = 0.0;
    eye_shape[0] += t.eye_saccade_fit.shape.a;
    eye_shape[1] += t.eye_saccade_fit.shape.b;
    eye_shape[2] += t.eye_vor_fit.shape.a;
    eye_shape[3] += t.eye_vor_fit.shape.b;
    head_shape[0] += t.head_movement_fit.shape.a;
    head_shape[1] += t.head_movement_fit.shape.b;
  }
  if (fits.empty()) {
    return absl::FailedPreconditionError(
        "trajectory fit: no trial the segmentation could start from");
  }
  // The shapes start from the segmentation's per-trial fits, averaged.
  const double n = static_cast<double>(fits.size());
  for (double& v : eye_shape) v /= n;
  for (double& v : head_shape) v /= n;
  for (int k = 1; k < kEyeShapes; k += 2)
    eye_shape[k] = std::max(eye_shape[k], 1e-3);
  head_shape[1] = std::max(head_shape[1], 1e-3);

  TrajectoryShapes out;
  if (absl::Status s = FitShared<kEyeBlock, kEyeShapes>(
          fits, true, eye_shape, options.fit_max_iterations, &out.eye_rms_deg);
      !s.ok()) {
    return s;
  }
  if (absl::Status s = FitShared<kHeadBlock, kHeadShapes>(
          fits, false, head_shape, options.fit_max_iterations,
          &out.head_rms_deg);
      !s.ok()) {
    return s;
  }
  out.eye_saccade = {eye_shape[0], eye_shape[1]};
  out.eye_vor = {eye_shape[2], eye_shape[3]};
  out.head_movement = {head_shape[0], head_shape[1]};

  const double fps = options.table_fps;
  for (const TrialFit& f : fits) {
    TrialAnalysis& t = (*trials)[f.index];
    const double* h = f.head_params;
    // The eye block with t_E2 itself in place of z.
    double e[kEyeBlock];
    std::copy(f.eye_params, f.eye_params + kEyeBlock, e);
    e[0] = SaccadeStart(f.saccade_latest_s, f.eye_params[0]);
    // A part that ends after the last sample was not seen to end: its
    // duration and angle are guesses, which the tables must not average.
    const double eye_end = e[0] + e[1] + e[2];
    const double head_end = h[0] + h[1];
    if (eye_end > f.eye.time_s.back() || head_end > f.head.time_s.back()) {
      const bool eye = eye_end > f.eye.time_s.back();
      t.used = false;
      t.reason_kind = eye ? "VOR fit" : "head movement fit";
      t.reason = absl::StrCat(
          t.reason_kind, ": the fitted ", eye ? "VOR" : "head movement",
          " ends at t = ", FormatShortest(eye ? eye_end : head_end),
          " s, after the last ", eye ? "valid eye" : "head", " sample (t = ",
          FormatShortest(eye ? f.eye.time_s.back() : f.head.time_s.back()),
          " s): the recording does not show where it ends");
      continue;
    }
    t.t_e2_s = e[0];
    t.t_e3_s = e[0] + e[1];
    t.t_e4_s = e[0] + e[1] + e[2];
    t.t_h2_s = h[0];
    t.t_h3_s = h[0] + h[1];
    ParameterSet<double>& p = t.parameters;
    p.eye_latency = e[0] * fps;
    p.eye_saccade_duration = e[1] * fps;
    p.eye_vor_duration = e[2] * fps;
    p.eye_saccade_angle = e[3];
    p.eye_vor_angle = e[4];
    p.head_latency = h[0] * fps;
    p.head_movement_duration = h[1] * fps;
    p.head_movement_angle = h[2];
    struct Refit {
      const Samples* samples;
      bool eye;
      const double* params;
      const double* shared;
      int part;
      ShapeFit* fit;
    };
    const Refit refits[] = {
        {&f.eye, true, f.eye_params, eye_shape, 0, &t.eye_saccade_fit},
        {&f.eye, true, f.eye_params, eye_shape, 1, &t.eye_vor_fit},
        {&f.head, false, h, head_shape, 0, &t.head_movement_fit},
    };
    for (const Refit& r : refits) {
      absl::StatusOr<ShapeFit> fit =
          RefitShape(*r.samples, r.eye, r.params, f.saccade_latest_s, r.shared,
                     r.part, options.fit_max_iterations);
      if (!fit.ok()) return fit.status();
      *r.fit = *fit;
    }
  }
  return out;
}

}  // namespace headeye::calibration
