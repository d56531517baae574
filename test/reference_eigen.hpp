// reference_eigen.hpp - an independent Eigen implementation of the nasmc
// core, written from the public headers (controller.h, kinematic.h,
// model.h) and the paper, used as the golden model of the unit tests.
//
// Dynamic-size Eigen types throughout; speed over clarity is not a goal.
// Equation numbers refer to the paper
// (shared/paper/nasmc-discrete-time-paper.md).
#ifndef NASMC_TEST_REFERENCE_EIGEN_HPP
#define NASMC_TEST_REFERENCE_EIGEN_HPP

#include <cstdint>

#include <Eigen/Dense>

#include "nasmc/controller.h"
#include "nasmc/model.h"

namespace nasmc_ref {

using Eigen::MatrixXd;
using Eigen::VectorXd;

// theta (6) -> kappa (6), Euler at t0 (model.h):
// kappa = [th1/T0, th2/T0, th3, th1/T0 - th4, th5, th2/T0 - th6].
VectorXd kappa_from_theta(const VectorXd& theta, double t0);

// f(x) of (4): [(k3 x2^2 + k4 x1)/k1, (-k5 x1 x2 + k6 x2)/k2].
VectorXd dynamics_f(const VectorXd& kappa, const VectorXd& x);
// diag(g) of (4): [1/k1, 1/k2].
VectorXd dynamics_g(const VectorXd& kappa);
// Eq. (2) written as the matrix form x(k+1) = F(x) + G u + delta with
// G = diag(1/k1, 1/k2). delta may be empty (size 0) for none.
VectorXd dynamics_step(const VectorXd& kappa, const VectorXd& x, const VectorXd& u,
                       const VectorXd& delta);

// J(psi) = [cos, -a sin; sin, a cos] of (1).
MatrixXd jacobian(double psi, double a);
// Eq. (1): [rx, ry, psi](k+1) = pose + T0 [J; 0 1] x + [delta_r; 0].
VectorXd kinematics_step(const VectorXd& pose, const VectorXd& x, double a, double t0,
                         const VectorXd& delta_r);
// Base (axle midpoint) pose -> control point pose and back.
VectorXd base_to_point(const VectorXd& base, double a);
VectorXd point_to_base(const VectorXd& point, double a);

// Eq. (3), corrected form of kinematic.h:
// x_ref = (T0 J(psi))^-1 [r_ref(k+1) - r_ref(k) + b tanh(k r~ / b)].
struct KinematicResult {
  VectorXd x_ref;       // [m/s, rad/s]
  VectorXd pose_error;  // r~ = r_ref(k) - r(k) [m]
};
KinematicResult kinematic_control(const VectorXd& gain, const VectorXd& saturation, double a,
                                  double t0, const VectorXd& point, const VectorXd& ref_now,
                                  const VectorXd& ref_next);

// The RBF layer (14) on scaled inputs z_i = in_i / scale_i:
// out_j = exp(-||z - c_j||^2 / sigma_j^2).
struct Rbf {
  VectorXd scale;   // NASMC_RBF_INPUTS
  MatrixXd centre;  // NASMC_NEURONS x NASMC_RBF_INPUTS
  VectorXd width;   // NASMC_NEURONS
  static Rbf from(const nasmc_rbf& r);
  VectorXd eval(const VectorXd& in) const;
};

// Everything nasmc_output carries, as Eigen vectors.
struct Output {
  VectorXd u, x_ref, x_ref_next, e, s, pose_error;
  VectorXd f_hat, g_hat, delta_hat, u_delta;
  double surface_energy = 0;
  double weight_norm_f = 0, weight_norm_g = 0, weight_norm_delta = 0;
  unsigned status = 0;
};

// The whole cascade of controller.h, one step at a time. It is built from
// the settings and an initial state: either initial_state(settings), the
// seeded draw as controller.h documents it, or a copy of a controller's
// state (to start the comparison from any point of a run).
class NasmcReference {
 public:
  NasmcReference(const nasmc_settings& settings, const nasmc_state& initial);

  // The state reset() documents: memories zero, g_hat = g_init, adaptive
  // theta_hat = adaptive_theta_init, no learning for the first
  // NASMC_DETECT_WINDOW + 1 samples, and with rng = seed the weights
  // w_f[0][..], w_f[1][..], w_delta[0][..], w_delta[1][..] in that order,
  // each weight_init_std * nasmc_rng_normal(&rng).
  static nasmc_state initial_state(const nasmc_settings& settings);

  const Output& step(const nasmc_input& in);
  const Output& output() const { return out_; }
  void set_oracle_theta(const nasmc_theta& theta);
  // Whether the core's limit detector has put the linear limit in effect
  // to the test: until then the linear command keeps (16)'s division by g.
  void set_linear_limit_judged(bool judged) { linear_limit_judged_ = judged; }

  // Learning state (same meaning as nasmc_state).
  const MatrixXd& w_f() const { return w_f_; }          // 2 x m
  const VectorXd& g_hat() const { return w_g_; }        // 2
  const MatrixXd& w_delta() const { return w_delta_; }  // 2 x m
  const VectorXd& e_sum() const { return e_sum_; }
  const VectorXd& u_prev() const { return u_prev_; }
  const MatrixXd& rls_covariance(int channel) const { return rls_cov_[channel]; }
  bool have_prev() const { return have_prev_; }

 private:
  double sgn(double s, int i) const;
  // (16)'s division by g: g near S = 0, at least far_g_floor far from it.
  VectorXd far_command(const VectorXd& v, const VectorXd& g, const VectorXd& x,
                       const VectorXd& s) const;

  nasmc_settings st_;
  Rbf rbf_f_, rbf_d_;
  VectorXd max_speed_, max_accel_, lambda_, alpha_, eta_, rho_;
  VectorXd oracle_kappa_, nominal_kappa_;
  // State.
  MatrixXd w_f_, w_delta_;
  MatrixXd rls_cov_[2];     // P_i, (m + 1) x (m + 1)
  VectorXd rls_error_var_;  // running spread^2 of the a priori error
  VectorXd w_g_, e_sum_, x_prev_, u_prev_, s_prev_, x_pred_, phi_prev_, psi_prev_;
  VectorXd e_p_prev_;
  Eigen::VectorXi clipped_prev_;
  bool linear_limit_judged_ = false;
  // Firmware model with the delay fixed at 0 and the limit detector off:
  // u_prev_ is then v(k-1), the command the firmware applied; quiet_
  // counts the samples before a channel learns again.
  Eigen::VectorXi quiet_;
  VectorXd sent_prev_;  // u(k-1) as sent: the configured limit binds it
  bool have_prev_ = false;
  std::uint64_t steps_ = 0;
  Output out_;
};

// splitmix64 (Steele, Lea, Flood 2014), the generator plant.h names.
std::uint64_t splitmix64_next(std::uint64_t* state);

}  // namespace nasmc_ref

#endif  // NASMC_TEST_REFERENCE_EIGEN_HPP
