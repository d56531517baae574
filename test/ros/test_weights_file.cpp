// Weights file: exact round trip, and every kind of damage refused.
#include <cstdio>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "weights_file.hpp"

using nasmc_node::Weights;
using nasmc_node::WeightsError;

namespace {

Weights sample_weights() {
  Weights w;
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      w.w_f[i][j] = 0.1 * (i + 1) + j / 3.0;
      w.w_delta[i][j] = -1e-7 * (j + 1) - i;
    }
    w.w_g[i] = 0.5 + i / 7.0;
  }
  return w;
}

std::string temp_path(const char* name) { return std::string(::testing::TempDir()) + "/" + name; }

void expect_error_mentions(const std::string& text, const std::string& word) {
  try {
    nasmc_node::parse_weights(text, "test");
    FAIL() << "accepted damaged weights; expected an error about " << word;
  } catch (const WeightsError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find(word)) << e.what();
  }
}

}  // namespace

TEST(WeightsFile, RoundTripIsExact) {
  const Weights w = sample_weights();
  const std::string path = temp_path("nasmc_weights_roundtrip.txt");
  nasmc_node::save_weights_file(path, w);
  const Weights r = nasmc_node::load_weights_file(path);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(w.w_g[i], r.w_g[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      EXPECT_EQ(w.w_f[i][j], r.w_f[i][j]);
      EXPECT_EQ(w.w_delta[i][j], r.w_delta[i][j]);
    }
  }
  std::remove(path.c_str());
}

TEST(WeightsFile, StateRoundTrip) {
  nasmc_state state{};
  nasmc_node::apply_weights(sample_weights(), &state);
  const Weights back = nasmc_node::weights_of(state);
  EXPECT_EQ(sample_weights().w_f[1][4], back.w_f[1][4]);
  EXPECT_EQ(sample_weights().w_g[1], back.w_g[1]);
}

TEST(WeightsFile, RefusesTruncation) {
  const std::string text = nasmc_node::format_weights(sample_weights());
  expect_error_mentions(text.substr(0, text.size() / 2), "checksum");
  expect_error_mentions("", "checksum");
}

TEST(WeightsFile, RefusesAnEditedNumber) {
  std::string text = nasmc_node::format_weights(sample_weights());
  const std::size_t at = text.find("w_g 2 ") + 6;
  text[at] = text[at] == '9' ? '8' : '9';
  expect_error_mentions(text, "checksum mismatch");
}

// Rewrites the body and re-signs it, as a different writer would.
std::string resigned(const std::string& body) {
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx",
                static_cast<unsigned long long>(nasmc_node::fnv1a64(body)));
  return body + "fnv1a64 " + sum + "\n";
}

TEST(WeightsFile, RefusesOtherVersionsSizesAndGarbage) {
  const std::string text = nasmc_node::format_weights(sample_weights());
  const std::string body = text.substr(0, text.rfind("fnv1a64 "));
  std::string other_version = body;
  other_version.replace(other_version.find("nasmc-weights 1"), 15, "nasmc-weights 2");
  expect_error_mentions(resigned(other_version), "version");

  std::string other_size = body;
  other_size.replace(other_size.find("neurons 5"), 9, "neurons 7");
  expect_error_mentions(resigned(other_size), "neurons");

  std::string nan_value = body;
  const std::size_t at = nan_value.find("w_g 2 ") + 6;
  nan_value.replace(at, nan_value.find(' ', at) - at, "nan");
  expect_error_mentions(resigned(nan_value), "finite");

  std::string short_row = body;
  const std::size_t row = short_row.find("w_g 2 ");
  const std::size_t end = short_row.find('\n', row);
  short_row.replace(row, end - row, "w_g 2 0.5");
  expect_error_mentions(resigned(short_row), "too few");

  expect_error_mentions(resigned("hello world\n"), "not a nasmc weights file");
}

TEST(WeightsFile, MissingFileIsAClearError) {
  try {
    nasmc_node::load_weights_file(temp_path("does_not_exist_weights.txt"));
    FAIL();
  } catch (const WeightsError& e) {
    EXPECT_NE(std::string::npos, std::string(e.what()).find("cannot open"));
  }
}
