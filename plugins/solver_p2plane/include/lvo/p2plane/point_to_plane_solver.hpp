#pragma once
// Dense scan-to-scan refinement: point-to-plane Gauss-Newton with projective data association on
// the organized range image (no k-d tree), plus the feature correspondences as point-to-point
// terms so that directions the geometry cannot pin down (a corridor's axis) are held by the image
// features.
//
//   E(T) = sum_i rho_s(n_i . (T p_i - q_i)) + feature_weight * sum_j w_j huber(|T a_j - b_j|)
//
// p_i: subsampled pixels of the current scan; q_i, n_i: the previous scan's point nearest to
// T p_i within a small window around the pixel T p_i projects to, and its image-neighbourhood
// normal; rho_s: robust kernel whose scale s shrinks over the iterations (coarse-to-fine in the
// residual, as in KISS-ICP's adaptive threshold); (a_j, b_j): feature inliers (cur, prev).
// Steps are taken on SE(3) from the left, T <- Exp(xi) T (Gauss-Newton on the linearised
// residuals); directions whose information is negligible are not updated (solution remapping,
// Zhang, Kaess & Singh, ICRA 2016), so a degenerate geometry keeps the seed there instead of
// following noise.
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "lvo/geometry/rigid_motion.hpp"
#include "lvo/p2plane/beam_model.hpp"
#include "lvo/p2plane/current_sweep.hpp"
#include "lvo/p2plane/dense_samples.hpp"
#include "lvo/p2plane/organized_cloud.hpp"
#include "lvo/p2plane/plane_normals.hpp"
#include "lvo/p2plane/sweep_undo.hpp"

namespace lvo::p2plane {

enum class DenseKernel { geman_mcclure, huber };

struct SolverOptions {
  SampleOptions samples;
  NormalOptions normals;
  /// Association window around the projected pixel. On undistorted scans the beam model maps a
  /// point to its own pixel exactly, so +-1 column only covers the rounding; motion-deskewed
  /// points are off their pixel's nominal ray by up to the sweep's displacement, and the nearest
  /// point on the same plane within the window still gives the right point-to-plane residual.
  int window_rows = 0;
  int window_cols = 1;
  double max_distance_m = 1.5;  ///< associations further apart (3D) are dropped
  DenseKernel kernel = DenseKernel::geman_mcclure;
  double kernel_scale_start_m = 0.4;  ///< scale of the first iteration; halves every iteration
  double kernel_scale_end_m = 0.02;   ///< down to this (about the range noise)
  int max_iterations = 8;
  double convergence_translation_m = 1e-4;  ///< stop once a step is smaller than both (at the end scale)
  double convergence_rotation_rad = 1e-5;
  std::size_t min_associations = 300;  ///< fewer dense residuals: the dense part fails
  double feature_weight = 0.1;          ///< weight of one feature pair relative to one dense residual
  double feature_kernel_scale_m = 0.05; ///< Huber scale of the feature residual norm
  bool use_feature_weights = true;      ///< multiply by the correspondences' weight field
  /// Eigen-directions of the (lever-arm scaled) normal matrix with less than this fraction of
  /// the largest eigenvalue are not updated (degenerate). Not larger: with continuous time the
  /// weakest direction is always a rotation traded against the angular velocity (the pose at the
  /// sweep's start against the rate through it) at 1e-3 to 3e-3 of the largest eigenvalue, in
  /// every simulated scene; 1e-3 froze it at the seed on some steps and not on others.
  double degenerate_eigenvalue_ratio = 1e-5;
  double max_correction_m = 0.5;    ///< the dense result may move this far from the seed ...
  double max_correction_rad = 0.087;  ///< ... and turn this much, or it is not trusted
  /// Continuous time (with an active CurrentSweep): how far the sweep velocity may leave the
  /// host's guess without evidence (a prior of one residual of kernel_scale_end_m per sigma).
  double sweep_prior_angular_rad_per_s = 0.5;
  double sweep_prior_linear_m_per_s = 0.05;
};

/// Feature correspondences (PointPairs: p_prev = T p_cur) and the subset to use.
struct FeatureTerms {
  geometry::PointPairs pairs;
  geometry::IndexSpan indices;
  std::span<const double> time_cur_s = {};  ///< firing time of each p_cur (continuous time), or empty
};

struct DenseResult {
  geometry::RigidMotion T_prev_cur;  ///< the refined motion, or the seed when !dense_ok
  bool dense_ok = false;
  std::string failure;               ///< why the dense part was not used (dense_ok false)
  int iterations = 0;
  std::size_t associations = 0;      ///< dense residuals within 3 end scales at the last iteration
  std::size_t features_used = 0;
  double rmse_m = 0.0;               ///< point-to-plane RMS of those associations
  /// Smallest / largest eigenvalue of the combined normal matrix with rotations scaled by the
  /// RMS sample range (so both blocks are in metres): 0 = some direction is not observed.
  double condition = 0.0;
  std::size_t degenerate_directions = 0;  ///< directions not updated at the last iteration
  /// Smallest / largest eigenvalue of the whole scaled system at the last iteration (pose and,
  /// with continuous time, the sweep velocity): what degenerate_eigenvalue_ratio is compared with.
  double weakest_eigenvalue_ratio = 0.0;
  bool has_sweep_velocity = false;        ///< the current sweep's velocity correction was estimated
  Eigen::Vector3d angular_correction_rad_per_s = Eigen::Vector3d::Zero();  ///< current frame
  Eigen::Vector3d linear_correction_m_per_s = Eigen::Vector3d::Zero();
  /// Continuous time: d(pose left increment (6), sweep correction (6)) / d(extra within-sweep
  /// change of the previous scan's deskew (6), of the current scan's (6), shift of the current
  /// scan's deskew velocity (6)) at the solution, to first order (lvo_pose_out.deskew_response;
  /// zero in the directions the solve froze).
  bool has_deskew_response = false;
  Eigen::Matrix<double, 12, 18> deskew_response = Eigen::Matrix<double, 12, 18>::Zero();
};

class PointToPlaneSolver {
 public:
  explicit PointToPlaneSolver(const SolverOptions& options) : options_(options) {}

  /// Refines `seed`. Never throws on degenerate input: dense_ok = false and T = seed instead.
  /// `prev_sweep`: how `prev` was motion-deskewed (null or inactive: it was not). `cur_sweep`
  /// (active): also estimate the current sweep's velocity correction (its state is updated).
  DenseResult solve(const OrganizedCloud& prev, const OrganizedCloud& cur, const FeatureTerms& features,
                    const geometry::RigidMotion& seed, const SweepUndo* prev_sweep = nullptr,
                    CurrentSweep* cur_sweep = nullptr);

  const SolverOptions& options() const { return options_; }

 private:
  /// State xi = (omega rad, upsilon m, d_omega rad/s, d_v m/s): the left increment of the pose,
  /// then the sweep velocity correction (continuous time only; else the first 6 are used).
  static constexpr int kDim = 12;
  using MatrixNd = Eigen::Matrix<double, kDim, kDim>;
  using VectorNd = Eigen::Matrix<double, kDim, 1>;
  using Matrix6d = Eigen::Matrix<double, 6, 6>;
  using Vector6d = Eigen::Matrix<double, 6, 1>;
  struct NormalEquations {
    MatrixNd H = MatrixNd::Zero();  ///< sum w J^T J (upper triangle)
    VectorNd g = VectorNd::Zero();  ///< sum w J^T r
    double weight_sum = 0.0;
    std::size_t dense = 0;          ///< dense residuals used
    std::size_t inliers = 0;        ///< ... within 3 end scales
    double inlier_sq_sum_m2 = 0.0;
    std::size_t features = 0;
    /// Continuous time: sum w b(tau) u u^T and sum w tau b(tau) u u^T (b = tau (tau - D) / 2, the
    /// profile of a within-sweep velocity change) and the C of the last accumulation, for
    /// deskew_response().
    Matrix6d H_bend = Matrix6d::Zero(), H_tau_bend = Matrix6d::Zero();
    Matrix6d C = Matrix6d::Identity();
  };
  struct Step {
    VectorNd xi = VectorNd::Zero();
    double condition = 0.0;  ///< of the pose block
    double weakest_ratio = 0.0;  ///< of the whole system
    std::size_t degenerate = 0;
    bool finite = false;
  };
  /// A dense residual's data: the sample, its associated previous point and normal.
  /// Both are float data of the previous scan (exactly representable: half the memory of doubles).
  struct Association {
    uint32_t sample = 0;
    Eigen::Vector3f q_prev_m, n_prev;
  };

  /// The sample's point in the current frame, redone for the current sweep correction.
  Eigen::Vector3d sample_point(std::size_t k) const;
  /// Associates every `stride`-th sample under T into associations_.
  void associate(const geometry::RigidMotion& T, int stride);
  /// Announces the previous scan's memory that the association of a sample projected to
  /// (row, col) / (row_f, col_f) reads (software prefetch; no effect on the result).
  void prefetch_window(int row, int col, double row_f, double col_f) const;
  /// Bilinear xyz of the previous scan at continuous pixel (row_f, col_f), if the four pixels
  /// around it are valid and on one surface (no depth jump); q is left alone otherwise.
  bool interpolate_at(double row_f, double col_f, Eigen::Vector3f& q) const;
  /// The IRLS normal equations of the dense residuals at T; `curvature`: weighted by the kernel's
  /// rho'' instead of rho'/r (the exact Hessian of the robust cost, for deskew_response()).
  void accumulate_dense(const geometry::RigidMotion& T, double scale_m, NormalEquations& ne, bool curvature = false) const;
  void accumulate_features(const FeatureTerms& features, const geometry::RigidMotion& T, NormalEquations& ne) const;
  Step solve_step(const NormalEquations& ne) const;
  /// H and g with the sweep-velocity prior added (continuous time), full (not just the upper triangle).
  void with_sweep_prior(const NormalEquations& ne, MatrixNd& H, VectorNd& g) const;
  /// State units: rotations times the lever arm, velocities times the RMS firing time.
  VectorNd state_scale() const;
  /// (angular, linear) precision of the sweep-velocity prior.
  std::pair<double, double> sweep_prior_precision() const;
  using DeskewResponse = Eigen::Matrix<double, 12, 18>;
  /// See DenseResult::deskew_response; the same well-observed directions as solve_step.
  DeskewResponse deskew_response(const NormalEquations& ne) const;
  bool continuous_time() const { return cur_sweep_ && cur_sweep_->active(); }

  SolverOptions options_;
  BeamModel beams_;
  PlaneNormals normals_;
  OrganizedCloud prev_;
  const SweepUndo* prev_sweep_ = nullptr;  ///< set for the duration of solve()
  CurrentSweep* cur_sweep_ = nullptr;      ///< set for the duration of solve()
  std::vector<DenseSample> samples_;
  std::vector<uint32_t> sample_column_;    ///< staggered column of each sample (continuous time)
  std::vector<uint32_t> feature_column_;   ///< column CurrentSweep::redo_at picks for each feature's time
  std::vector<Association> associations_;
  /// A sample of the association block in flight (see associate()).
  struct Pending {
    Eigen::Vector3f s;
    uint32_t sample = 0;
    int row = 0, col = 0;
    double row_f = 0, col_f = 0;
    bool found = false;
    int best_row = 0, best_col = 0;
    std::size_t best = 0;
  };
  static constexpr std::size_t kAssociationBlock = 32;
  std::array<Pending, kAssociationBlock> pending_;
  double lever_arm_m_ = 1.0;  ///< RMS range of the samples: converts rotation to metres
};

}  // namespace lvo::p2plane
