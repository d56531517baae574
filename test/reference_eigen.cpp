// reference_eigen.cpp - see reference_eigen.hpp.
#include "reference_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "nasmc/plant.h"

namespace nasmc_ref {

namespace {

VectorXd vec2(const double v[2]) {
  VectorXd r(2);
  r << v[0], v[1];
  return r;
}

VectorXd vec3(const double v[3]) {
  VectorXd r(3);
  r << v[0], v[1], v[2];
  return r;
}

double clamp(double v, double lo, double hi) { return v < lo ? lo : (v > hi ? hi : v); }

// Finite and plausible, as controller.h defines it: coordinates within
// NASMC_MAX_COORDINATE, speeds within NASMC_SPEED_PLAUSIBILITY limits.
bool acceptable(const nasmc_input& in, const nasmc_settings& s) {
  for (double v : in.pose) {
    if (!(std::fabs(v) <= NASMC_MAX_COORDINATE)) return false;
  }
  for (int i = 0; i < 2; ++i) {
    if (!(std::fabs(in.speed[i]) <= NASMC_SPEED_PLAUSIBILITY * s.max_speed[i])) return false;
  }
  for (const auto& r : in.ref) {
    if (!(std::fabs(r[0]) <= NASMC_MAX_COORDINATE) || !(std::fabs(r[1]) <= NASMC_MAX_COORDINATE))
      return false;
  }
  return true;
}

}  // namespace

VectorXd kappa_from_theta(const VectorXd& theta, double t0) {
  VectorXd k(6);
  k(0) = theta(0) / t0;
  k(1) = theta(1) / t0;
  k(2) = theta(2);
  k(3) = theta(0) / t0 - theta(3);
  k(4) = theta(4);
  k(5) = theta(1) / t0 - theta(5);
  return k;
}

VectorXd dynamics_f(const VectorXd& kappa, const VectorXd& x) {
  // F(x) = K^-1 [k3 x2^2 + k4 x1; -k5 x1 x2 + k6 x2], K = diag(k1, k2).
  MatrixXd k_inv = MatrixXd::Zero(2, 2);
  k_inv(0, 0) = 1.0 / kappa(0);
  k_inv(1, 1) = 1.0 / kappa(1);
  VectorXd n(2);
  n(0) = kappa(2) * x(1) * x(1) + kappa(3) * x(0);
  n(1) = -kappa(4) * x(0) * x(1) + kappa(5) * x(1);
  return k_inv * n;
}

VectorXd dynamics_g(const VectorXd& kappa) {
  VectorXd g(2);
  g << 1.0 / kappa(0), 1.0 / kappa(1);
  return g;
}

VectorXd dynamics_step(const VectorXd& kappa, const VectorXd& x, const VectorXd& u,
                       const VectorXd& delta) {
  MatrixXd g = dynamics_g(kappa).asDiagonal();
  VectorXd next = dynamics_f(kappa, x) + g * u;
  if (delta.size() == 2) next += delta;
  return next;
}

MatrixXd jacobian(double psi, double a) {
  MatrixXd j(2, 2);
  j << std::cos(psi), -a * std::sin(psi), std::sin(psi), a * std::cos(psi);
  return j;
}

VectorXd kinematics_step(const VectorXd& pose, const VectorXd& x, double a, double t0,
                         const VectorXd& delta_r) {
  MatrixXd b = MatrixXd::Zero(3, 2);
  b.topRows(2) = jacobian(pose(2), a);
  b(2, 1) = 1.0;
  VectorXd next = t0 * b * x + pose;
  if (delta_r.size() == 2) next.head(2) += delta_r;
  return next;
}

VectorXd base_to_point(const VectorXd& base, double a) {
  VectorXd p = base;
  p(0) += a * std::cos(base(2));
  p(1) += a * std::sin(base(2));
  return p;
}

VectorXd point_to_base(const VectorXd& point, double a) {
  VectorXd b = point;
  b(0) -= a * std::cos(point(2));
  b(1) -= a * std::sin(point(2));
  return b;
}

KinematicResult kinematic_control(const VectorXd& gain, const VectorXd& saturation, double a,
                                  double t0, const VectorXd& point, const VectorXd& ref_now,
                                  const VectorXd& ref_next) {
  KinematicResult r;
  r.pose_error = ref_now - point.head(2);
  VectorXd v = ref_next - ref_now;
  for (int i = 0; i < 2; ++i) {
    v(i) += saturation(i) * std::tanh(gain(i) * r.pose_error(i) / saturation(i));
  }
  MatrixXd m = t0 * jacobian(point(2), a);
  r.x_ref = m.partialPivLu().solve(v);
  return r;
}

Rbf Rbf::from(const nasmc_rbf& r) {
  Rbf out;
  out.scale.resize(NASMC_RBF_INPUTS);
  out.centre.resize(NASMC_NEURONS, NASMC_RBF_INPUTS);
  out.width.resize(NASMC_NEURONS);
  for (int i = 0; i < NASMC_RBF_INPUTS; ++i) out.scale(i) = r.scale[i];
  for (int j = 0; j < NASMC_NEURONS; ++j) {
    out.width(j) = r.width[j];
    for (int i = 0; i < NASMC_RBF_INPUTS; ++i) out.centre(j, i) = r.centre[j][i];
  }
  return out;
}

VectorXd Rbf::eval(const VectorXd& in) const {
  VectorXd z = in.cwiseQuotient(scale);
  VectorXd out(centre.rows());
  for (int j = 0; j < centre.rows(); ++j) {
    VectorXd d = z - centre.row(j).transpose();
    out(j) = std::exp(-d.squaredNorm() / (width(j) * width(j)));
  }
  return out;
}

NasmcReference::NasmcReference(const nasmc_settings& settings, const nasmc_state& initial)
    : st_(settings) {
  rbf_f_ = Rbf::from(st_.rbf_f);
  rbf_d_ = Rbf::from(st_.rbf_delta);
  max_speed_ = vec2(st_.max_speed);
  max_accel_ = vec2(st_.max_accel);
  lambda_ = vec2(st_.lambda);
  alpha_ = vec2(st_.alpha);
  eta_ = vec2(st_.eta);
  rho_ = lambda_ * st_.t0 - VectorXd::Ones(2);
  set_oracle_theta(st_.oracle_theta);
  {
    VectorXd th(6);
    for (int i = 0; i < 6; ++i) th(i) = st_.nominal_theta.theta[i];
    nominal_kappa_ = kappa_from_theta(th, st_.t0);
  }

  w_f_.resize(2, NASMC_NEURONS);
  w_delta_.resize(2, NASMC_NEURONS);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      w_f_(i, j) = initial.w_f[i][j];
      w_delta_(i, j) = initial.w_delta[i][j];
    }
  }
  w_g_ = vec2(initial.w_g);
  for (int i = 0; i < 2; ++i) {
    rls_cov_[i].resize(NASMC_RLS_PARAMS, NASMC_RLS_PARAMS);
    for (int j = 0; j < NASMC_RLS_PARAMS; ++j)
      for (int l = 0; l < NASMC_RLS_PARAMS; ++l) rls_cov_[i](j, l) = initial.rls_cov[i][j][l];
  }
  rls_error_var_ = vec2(initial.rls_error_var);
  e_sum_ = vec2(initial.e_sum);
  x_prev_ = vec2(initial.x_prev);
  u_prev_ = vec2(initial.fw.applied);
  sent_prev_ = vec2(initial.u_prev);
  quiet_.resize(2);
  quiet_ << initial.fw.quiet[0], initial.fw.quiet[1];
  s_prev_ = vec2(initial.s_prev);
  x_pred_ = vec2(initial.x_pred);
  e_p_prev_ = vec2(initial.e_p_prev);
  phi_prev_.resize(NASMC_NEURONS);
  psi_prev_.resize(NASMC_NEURONS);
  for (int j = 0; j < NASMC_NEURONS; ++j) {
    phi_prev_(j) = initial.phi_prev[j];
    psi_prev_(j) = initial.psi_prev[j];
  }
  clipped_prev_.resize(2);
  clipped_prev_ << initial.clipped_prev[0], initial.clipped_prev[1];
  have_prev_ = initial.have_prev != 0;
  steps_ = initial.steps;
}

nasmc_state NasmcReference::initial_state(const nasmc_settings& settings) {
  nasmc_state st;
  std::memset(&st, 0, sizeof st);
  std::uint64_t rng = settings.seed;
  for (auto& row : st.w_f) {
    for (double& w : row) w = settings.weight_init_std * nasmc_rng_normal(&rng);
  }
  for (auto& row : st.w_delta) {
    for (double& w : row) w = settings.weight_init_std * nasmc_rng_normal(&rng);
  }
  // The draw starts inside the projection set: rows scaled onto the ball.
  auto onto_ball = [](double* row, double bound) {
    Eigen::Map<Eigen::VectorXd> v(row, NASMC_NEURONS);
    const double norm = v.norm();
    if (norm > bound) v *= bound / norm;
  };
  for (auto& row : st.w_f) onto_ball(row, settings.bound_f);
  for (auto& row : st.w_delta) onto_ball(row, settings.bound_delta);
  st.w_g[0] = settings.g_init[0];
  st.w_g[1] = settings.g_init[1];
  for (int i = 0; i < 6; ++i) st.theta_hat[i] = settings.adaptive_theta_init.theta[i];
  st.fw.quiet[0] = st.fw.quiet[1] = NASMC_DETECT_WINDOW + 1;
  for (auto& p : st.rls_cov)
    for (int j = 0; j < NASMC_RLS_PARAMS; ++j) p[j][j] = settings.rls_initial_covariance;
  for (auto& v : st.rls_error_var) v = NASMC_RLS_CHANGE_ERROR_INIT * NASMC_RLS_CHANGE_ERROR_INIT;
  return st;
}

void NasmcReference::set_oracle_theta(const nasmc_theta& theta) {
  VectorXd th(6);
  for (int i = 0; i < 6; ++i) th(i) = theta.theta[i];
  oracle_kappa_ = kappa_from_theta(th, st_.t0);
}

VectorXd NasmcReference::far_command(const VectorXd& v, const VectorXd& g, const VectorXd& x,
                                     const VectorXd& s) const {
  VectorXd u(2);
  for (int i = 0; i < 2; ++i) {
    const double r = s(i) / st_.far_width[i];
    // the relative f_hat and the known models only
    const bool relative = st_.type != NASMC_NASMC || st_.f_structure == NASMC_F_RELATIVE;
    const bool waits = i == 0 && st_.detect_limits && !linear_limit_judged_;
    double floor = relative && !waits ? st_.far_g_floor[i] : 0.0;
    // at most far_g_max_ratio g where that cap is set
    const double ratio = st_.far_g_max_ratio[i];
    if (ratio > 0.0) floor = std::min(floor, ratio * g(i));
    if (floor > g(i)) {
      // u - x = (v - g x) / g_cmd: the speed change asked for, divided by
      // g blended towards the floor as r^2 / (1 + r^2)
      const double g_cmd = g(i) + (floor - g(i)) * r * r / (1.0 + r * r);
      u(i) = x(i) + (v(i) - g(i) * x(i)) / g_cmd;
    } else {
      u(i) = v(i) / g(i);
    }
  }
  return u;
}

double NasmcReference::sgn(double s, int i) const {
  const double phi = st_.boundary_layer[i];
  if (phi > 0) return clamp(s / phi, -1.0, 1.0);
  return s > 0 ? 1.0 : (s < 0 ? -1.0 : 0.0);
}

const Output& NasmcReference::step(const nasmc_input& in) {
  const double t0 = st_.t0;
  out_ = Output();
  const VectorXd zero2 = VectorXd::Zero(2);
  out_.u = out_.x_ref = out_.x_ref_next = out_.e = out_.s = zero2;
  out_.pose_error = out_.f_hat = out_.g_hat = out_.delta_hat = zero2;
  out_.u_delta = zero2;

  if (!acceptable(in, st_)) {
    // Rejected: zero command, remembered for the rate limit; no learning,
    // no integral; the next step has no valid predecessor.
    // The zero goes to the firmware, which ramps down to it at its limit.
    out_.status = NASMC_STATUS_INPUT_REJECTED | NASMC_STATUS_ADAPTATION_FROZEN;
    for (int i = 0; i < 2; ++i) {
      const double step = max_accel_(i) * st_.t0;
      u_prev_(i) =
          clamp(clamp(0.0, u_prev_(i) - step, u_prev_(i) + step), -max_speed_(i), max_speed_(i));
      quiet_(i) = std::max(quiet_(i), 2);
    }
    sent_prev_ = zero2;
    have_prev_ = false;
    return out_;
  }

  const VectorXd x = vec2(in.speed);
  const VectorXd ref0 = vec2(in.ref[0]);
  const VectorXd ref1 = vec2(in.ref[1]);
  const VectorXd ref2 = vec2(in.ref[2]);
  const VectorXd gain = vec2(st_.kinematic.gain);
  const VectorXd sat = vec2(st_.kinematic.saturation);

  // 1. x_ref(k) at the measured control point.
  const VectorXd point = base_to_point(vec3(in.pose), st_.a);
  KinematicResult now = kinematic_control(gain, sat, st_.a, t0, point, ref0, ref1);
  // 2. x_ref(k+1) at the pose predicted by (1), no slip.
  const VectorXd point_next = kinematics_step(point, x, st_.a, t0, VectorXd());
  KinematicResult next = kinematic_control(gain, sat, st_.a, t0, point_next, ref1, ref2);
  VectorXd x_ref = now.x_ref;
  VectorXd x_ref_next = next.x_ref;
  for (int i = 0; i < 2; ++i) {
    const double m = max_speed_(i);
    if (std::fabs(x_ref(i)) > m || std::fabs(x_ref_next(i)) > m) {
      out_.status |= NASMC_STATUS_REF_LIMITED;
    }
    x_ref(i) = clamp(x_ref(i), -m, m);
    x_ref_next(i) = clamp(x_ref_next(i), -m, m);
  }

  // 3. e(k) (5) and S(k) (6).
  const VectorXd e = x - x_ref;
  const VectorXd s = e + lambda_.cwiseProduct(e_sum_);

  // 4. Adaptation (28)-(30) with the regressors of step k-1.
  // ADAPTATION_FROZEN means "no weight update this step", whatever the
  // type (only NASMC_NASMC ever updates).
  const bool adaptive = st_.type == NASMC_NASMC;
  Eigen::VectorXi learn(2);
  for (int i = 0; i < 2; ++i) {
    learn(i) = quiet_(i) == 0;
    if (quiet_(i) > 0) --quiet_(i);
  }
  {
    bool updated = false;
    if (adaptive && have_prev_ && !in.freeze_adaptation) {
      for (int i = 0; i < 2; ++i) {
        // The error signal of the gradient laws: S_i(k) as printed, or the
        // one-step prediction error x_i(k) - x_hat_i(k) (adaptation_signal).
        const bool by_surface = st_.adaptation_signal == NASMC_ADAPT_SURFACE;
        const double prediction_error = x(i) - x_pred_(i);
        const double err = by_surface ? s(i) : prediction_error;
        const bool rls = st_.adaptation_law == NASMC_LAW_RLS;
        // g_hat multiplies v - x in the relative form, v otherwise.
        const double g_reg =
            st_.f_structure == NASMC_F_RELATIVE ? u_prev_(i) - x_prev_(i) : u_prev_(i);
        if (!learn(i)) continue;
        updated = true;
        if (rls) {
          // Textbook exponentially weighted least squares on
          // q = [phi(k-1); g regressor] for [W_fi, g_hat_i].
          VectorXd q(NASMC_RLS_PARAMS);
          q << phi_prev_, g_reg;
          MatrixXd& p = rls_cov_[i];
          const double mu = st_.rls_forgetting;
          // A jump of the error far outside its running spread: P += beta q q^T,
          // beta such that q^T P q reaches rls_change_covariance (delay here is
          // 0), then g_hat's diagonal entry raised to at least P(0)'s.
          const double threshold = st_.rls_change_threshold[i];
          if (threshold > 0.0) {
            const double floor =
                i == 0 ? NASMC_RLS_CHANGE_ERROR_FLOOR_LINEAR : NASMC_RLS_CHANGE_ERROR_FLOOR_ANGULAR;
            const double e2 = prediction_error * prediction_error;
            const double spread2 = std::max(rls_error_var_(i), floor * floor);
            const double qpq = q.dot(p * q);
            const double qq = q.squaredNorm();
            if (e2 > threshold * threshold * spread2 && qpq < st_.rls_change_covariance &&
                qq > 0.0 && st_.rls_change_max_delay >= 0.0) {
              p += (st_.rls_change_covariance - qpq) / (qq * qq) * (q * q.transpose());
              const int g = NASMC_NEURONS;
              p(g, g) = std::max(p(g, g), st_.rls_initial_covariance);
              out_.status |= NASMC_STATUS_MODEL_CHANGED;
            }
            rls_error_var_(i) +=
                NASMC_RLS_CHANGE_ERROR_RATE *
                (std::min(e2, threshold * threshold * rls_error_var_(i)) - rls_error_var_(i));
          }
          const VectorXd gain = p * q / (mu + q.dot(p * q));
          VectorXd theta(NASMC_RLS_PARAMS);
          theta << w_f_.row(i).transpose(), w_g_(i);
          theta += gain * prediction_error;
          w_f_.row(i) = theta.head(NASMC_NEURONS).transpose();
          w_g_(i) = theta(NASMC_NEURONS);
          p = (p - gain * q.transpose() * p) / mu;
          const double trace = p.trace();
          if (trace > st_.rls_max_trace) p *= st_.rls_max_trace / trace;
        } else {
          w_f_.row(i) += st_.gamma_f * err * phi_prev_.transpose();
          w_g_(i) += st_.gamma_g * err * g_reg;
        }
        // sigma-modification: W <- (1 - sigma) W + dW
        w_f_.row(i) *= 1.0 - st_.leakage;
        w_delta_.row(i) =
            (1.0 - st_.leakage) * w_delta_.row(i) + st_.gamma_delta * err * psi_prev_.transpose();
        const double nf = w_f_.row(i).norm();
        if (nf > st_.bound_f) {
          w_f_.row(i) *= st_.bound_f / nf;
          out_.status |= NASMC_STATUS_WEIGHTS_PROJECTED;
        }
        const double nd = w_delta_.row(i).norm();
        if (nd > st_.bound_delta) {
          w_delta_.row(i) *= st_.bound_delta / nd;
          out_.status |= NASMC_STATUS_WEIGHTS_PROJECTED;
        }
        if (w_g_(i) < st_.g_min || w_g_(i) > st_.g_max) {
          w_g_(i) = clamp(w_g_(i), st_.g_min, st_.g_max);
          out_.status |= NASMC_STATUS_G_CLAMPED;
        }
      }
    }
    if (!updated) out_.status |= NASMC_STATUS_ADAPTATION_FROZEN;
  }

  // 5. Regressors of step k.
  VectorXd x_bar(NASMC_RBF_INPUTS), s_bar(NASMC_RBF_INPUTS);
  x_bar << x, x_prev_, x_ref_next, u_prev_;
  s_bar << s, s_prev_, x_ref_next, u_prev_;
  const VectorXd phi = rbf_f_.eval(x_bar);
  const VectorXd psi = rbf_d_.eval(s_bar);

  // 6. The dynamic controller.
  VectorXd sg(2);
  sg << sgn(s(0), 0), sgn(s(1), 1);
  VectorXd u(2);
  const VectorXd e_p = x_ref - x;
  // alpha in effect: alpha (1 + (gain - 1) / (1 + (S / width)^2)), at
  // most 1 / T0.
  VectorXd alpha = alpha_;
  for (int i = 0; i < 2; ++i) {
    const double r = s(i) / st_.alpha_near_width[i];
    alpha(i) =
        std::min(alpha_(i) * (1.0 + (st_.alpha_near_gain[i] - 1.0) / (1.0 + r * r)), 1.0 / t0);
  }
  // The robust term serves the NA-SMC, the SMC and the oracle alike.
  VectorXd u_delta = zero2;
  if (st_.robust_enabled) {
    for (int i = 0; i < 2; ++i) {
      // (41)-(46): theta2 = (|alpha T0 S| + alpha0)^2,
      // theta1 = 2 |alpha T0 S| + 2 alpha0 + 2 |S|,
      // Delta = kappa (-theta2 + sqrt(theta1^2 - 4 theta2)) / 2, capped.
      const double p = std::fabs(alpha(i) * t0 * s(i));
      const double th2 = (p + st_.robust_alpha0) * (p + st_.robust_alpha0);
      const double th1 = 2.0 * p + 2.0 * st_.robust_alpha0 + 2.0 * std::fabs(s(i));
      double delta = 0.5 * (-th2 + std::sqrt(th1 * th1 - 4.0 * th2));
      delta = clamp(st_.robust_gain * delta, 0.0, st_.robust_max[i]);
      u_delta(i) = -delta * sg(i);
    }
  }
  switch (st_.type) {
    case NASMC_NASMC: {
      VectorXd f_hat = w_f_ * phi;
      if (st_.f_structure == NASMC_F_INCREMENT) f_hat += x;
      if (st_.f_structure == NASMC_F_RELATIVE) f_hat += (VectorXd::Ones(2) - w_g_).cwiseProduct(x);
      const VectorXd delta_hat = w_delta_ * psi;
      const VectorXd v = -f_hat - delta_hat + x_ref_next - rho_.cwiseProduct(e) -
                         alpha.cwiseProduct(s) * t0 - eta_.cwiseProduct(sg) * t0 + u_delta;
      u = far_command(v, w_g_, x, s);
      out_.f_hat = f_hat;
      out_.g_hat = w_g_;
      out_.delta_hat = delta_hat;
      out_.u_delta = u_delta;
      break;
    }
    case NASMC_SMC:
    case NASMC_ORACLE: {
      // smc: the nominal robot's f and g; the oracle: the true robot's.
      const VectorXd& kappa = st_.type == NASMC_SMC ? nominal_kappa_ : oracle_kappa_;
      const VectorXd f = dynamics_f(kappa, x);
      const VectorXd g = dynamics_g(kappa);
      const VectorXd v = -f + x_ref_next - rho_.cwiseProduct(e) - alpha.cwiseProduct(s) * t0 -
                         eta_.cwiseProduct(sg) * t0 + u_delta;
      u = far_command(v, g, x, s);
      out_.f_hat = f;
      out_.g_hat = g;
      out_.u_delta = u_delta;
      break;
    }
    case NASMC_PID: {
      // Integral: the sum over i < k kept in e_sum (of e = -e_p).
      for (int i = 0; i < 2; ++i) {
        const double deriv = have_prev_ ? (e_p(i) - e_p_prev_(i)) / t0 : 0.0;
        u(i) =
            x_ref(i) + st_.pid_kp[i] * e_p(i) - st_.pid_ki[i] * e_sum_(i) + st_.pid_kd[i] * deriv;
      }
      break;
    }
    case NASMC_KINEMATIC:
    default: u = x_ref; break;
  }

  // 7. Rate, then magnitude; anti-windup of the sliding integral.
  Eigen::VectorXi clipped = Eigen::VectorXi::Zero(2);
  for (int i = 0; i < 2; ++i) {
    const double step = max_accel_(i) * t0;
    const double lo = u_prev_(i) - step, hi = u_prev_(i) + step;
    if (u(i) < lo || u(i) > hi) {
      u(i) = clamp(u(i), lo, hi);
      out_.status |= NASMC_STATUS_ACCEL_LIMITED;
      clipped(i) = 1;
    }
    // the commands as sent: one step of the configured limit apart
    const double sent_lo = sent_prev_(i) - step, sent_hi = sent_prev_(i) + step;
    if (u(i) < sent_lo || u(i) > sent_hi) {
      u(i) = clamp(u(i), sent_lo, sent_hi);
      out_.status |= NASMC_STATUS_ACCEL_LIMITED;
      clipped(i) = 1;
    }
    if (std::fabs(u(i)) > max_speed_(i)) {
      u(i) = clamp(u(i), -max_speed_(i), max_speed_(i));
      out_.status |= NASMC_STATUS_SPEED_LIMITED;
      clipped(i) = 1;
    }
    if (!clipped(i)) e_sum_(i) += e(i) * t0;
  }

  x_prev_ = x;
  // The firmware applies u from its last setpoint at its limit: after a
  // stop the two can disagree, and such a sample teaches nothing.
  for (int i = 0; i < 2; ++i) {
    const double step = max_accel_(i) * t0;
    const double v =
        clamp(clamp(u(i), u_prev_(i) - step, u_prev_(i) + step), -max_speed_(i), max_speed_(i));
    if (std::fabs(v - u(i)) > 1e-12) quiet_(i) = std::max(quiet_(i), 2);
    u_prev_(i) = v;
  }
  sent_prev_ = u;
  // x_hat(k+1) = f_hat + g_hat v + delta_hat with the command as applied.
  x_pred_ = out_.f_hat + out_.g_hat.cwiseProduct(u_prev_) + out_.delta_hat;
  s_prev_ = s;
  phi_prev_ = phi;
  psi_prev_ = psi;
  e_p_prev_ = e_p;
  clipped_prev_ = clipped;
  have_prev_ = true;
  ++steps_;

  out_.u = u;
  out_.x_ref = x_ref;
  out_.x_ref_next = x_ref_next;
  out_.e = e;
  out_.s = s;
  out_.pose_error = now.pose_error;
  out_.surface_energy = 0.5 * s.squaredNorm();
  out_.weight_norm_f = w_f_.norm();
  out_.weight_norm_g = w_g_.norm();
  out_.weight_norm_delta = w_delta_.norm();
  return out_;
}

std::uint64_t splitmix64_next(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace nasmc_ref
