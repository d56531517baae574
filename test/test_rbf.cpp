// test_rbf.cpp - the RBF layer against the Eigen reference, and its peaks
// at the centres.
#include <gtest/gtest.h>

#include <cstdint>

#include "controller_test_support.hpp"
#include "reference_eigen.hpp"

namespace {

using namespace nasmc_test;

TEST(Rbf, MatchesReferenceAndPeaksAtItsCentres) {
  const nasmc_settings s = default_settings(NASMC_NASMC);
  const nasmc_ref::Rbf ref = nasmc_ref::Rbf::from(s.rbf_f);
  uint64_t rng = 99;
  for (int n = 0; n < 200; ++n) {
    double in[NASMC_RBF_INPUTS], out[NASMC_NEURONS];
    Eigen::VectorXd v(NASMC_RBF_INPUTS);
    for (int i = 0; i < NASMC_RBF_INPUTS; ++i) {
      in[i] = (2 * nasmc_rng_uniform(&rng) - 1) * s.rbf_f.scale[i];
      v(i) = in[i];
    }
    nasmc_rbf_eval(&s.rbf_f, in, out);
    const Eigen::VectorXd r = ref.eval(v);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_NEAR(out[j], r(j), 1e-14);
      EXPECT_GT(out[j], 0.0);
      EXPECT_LE(out[j], 1.0);
    }
  }
  // At centre j (in input units: c_j * scale) neuron j gives exactly 1.
  for (int j = 0; j < NASMC_NEURONS; ++j) {
    double in[NASMC_RBF_INPUTS], out[NASMC_NEURONS];
    for (int i = 0; i < NASMC_RBF_INPUTS; ++i) {
      in[i] = s.rbf_f.centre[j][i] * s.rbf_f.scale[i];
    }
    nasmc_rbf_eval(&s.rbf_f, in, out);
    EXPECT_NEAR(out[j], 1.0, 1e-14);
  }
}

}  // namespace
