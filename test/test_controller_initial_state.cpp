// test_controller_initial_state.cpp - the seeded initial weights (the
// documented draw order, inside the projection set) and what
// nasmc_controller_reset restores.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "controller_test_support.hpp"
#include "reference_eigen.hpp"

namespace {

using namespace nasmc_test;

TEST(ControllerReset, WeightsAreSeededAndReproducible) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.1;
  s.seed = 5;
  nasmc_controller a = make_controller(s), b = make_controller(s);
  s.seed = 6;
  nasmc_controller c = make_controller(s);
  double diff = 0, sum = 0, sq = 0;
  for (int i = 0; i < 2; ++i) {
    EXPECT_DOUBLE_EQ(a.state.w_g[i], s.g_init[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(a.state.w_f[i][j], b.state.w_f[i][j]);
      EXPECT_EQ(a.state.w_delta[i][j], b.state.w_delta[i][j]);
      diff += std::fabs(a.state.w_f[i][j] - c.state.w_f[i][j]) +
              std::fabs(a.state.w_delta[i][j] - c.state.w_delta[i][j]);
      for (double w : {a.state.w_f[i][j], a.state.w_delta[i][j]}) {
        sum += w;
        sq += w * w;
      }
    }
  }
  EXPECT_GT(diff, 1e-6);
  // 20 draws of N(0, 0.1^2): the sample spread is well inside (0.03, 0.2).
  const double n = 4 * NASMC_NEURONS;
  const double sd = std::sqrt(sq / n - (sum / n) * (sum / n));
  EXPECT_GT(sd, 0.03);
  EXPECT_LT(sd, 0.2);
}

TEST(ControllerReset, WeightsFollowTheDocumentedDrawOrder) {
  for (uint64_t seed : {1ull, 2ull, 977ull}) {
    nasmc_settings s = default_settings(NASMC_NASMC);
    s.weight_init_std = 0.2;
    s.seed = seed;
    const nasmc_controller c = make_controller(s);
    const nasmc_state want = nasmc_ref::NasmcReference::initial_state(s);
    for (int i = 0; i < 2; ++i) {
      for (int j = 0; j < NASMC_NEURONS; ++j) {
        EXPECT_EQ(c.state.w_f[i][j], want.w_f[i][j]) << seed << " w_f " << i << j;
        EXPECT_EQ(c.state.w_delta[i][j], want.w_delta[i][j]) << seed << " w_delta " << i << j;
      }
      EXPECT_EQ(c.state.w_g[i], want.w_g[i]);
    }
  }
}

TEST(ControllerReset, ZeroStdStartsFromZeroWeights) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.0;
  nasmc_controller c = make_controller(s);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(c.state.w_f[i][j], 0.0);
      EXPECT_EQ(c.state.w_delta[i][j], 0.0);
    }
  }
}

TEST(ControllerReset, ResetRestoresTheInitialStateAfterARun) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 0.05;
  Loop loop(s, disturbed_plant(), pentagon());
  const nasmc_state initial = loop.ctl.state;
  loop.run(100, nullptr, nullptr);
  EXPECT_NE(std::memcmp(&initial.w_f, &loop.ctl.state.w_f, sizeof initial.w_f), 0);
  nasmc_controller_reset(&loop.ctl);
  const nasmc_state& st = loop.ctl.state;
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(st.w_g[i], initial.w_g[i]);
    EXPECT_EQ(st.e_sum[i], 0.0);
    EXPECT_EQ(st.u_prev[i], 0.0);
    EXPECT_EQ(st.s_prev[i], 0.0);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(st.w_f[i][j], initial.w_f[i][j]);
      EXPECT_EQ(st.w_delta[i][j], initial.w_delta[i][j]);
    }
  }
  EXPECT_EQ(st.have_prev, 0);
  EXPECT_EQ(st.steps, 0u);
}

TEST(ControllerReset, LargeInitialWeightsStartInsideTheProjectionSet) {
  nasmc_settings s = default_settings(NASMC_NASMC);
  s.weight_init_std = 100.0;
  const nasmc_controller c = make_controller(s);
  const nasmc_state ref = nasmc_ref::NasmcReference::initial_state(s);
  for (int i = 0; i < 2; ++i) {
    double nf = 0, nd = 0;
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      nf += c.state.w_f[i][j] * c.state.w_f[i][j];
      nd += c.state.w_delta[i][j] * c.state.w_delta[i][j];
      EXPECT_NEAR(c.state.w_f[i][j], ref.w_f[i][j], 1e-12);
    }
    EXPECT_NEAR(std::sqrt(nf), s.bound_f, 1e-9);  // std 100 lands on the sphere
    EXPECT_NEAR(std::sqrt(nd), s.bound_delta, 1e-9);
  }
}

}  // namespace
