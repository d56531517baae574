#include "weights_file.hpp"

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <vector>

namespace nasmc_node {
namespace {

const char kMagic[] = "nasmc-weights";
const int kVersion = 1;
const char kChecksumTag[] = "fnv1a64 ";

void write_row(std::ostringstream& out, const char* name, const double* values, int rows,
               int cols) {
  out << name << ' ' << rows;
  if (cols > 0) out << ' ' << cols;
  const int n = rows * (cols > 0 ? cols : 1);
  for (int i = 0; i < n; ++i) out << ' ' << values[i];
  out << '\n';
}

// Reads "name rows [cols] v..." into values; exact sizes required.
void read_row(const std::string& line, const char* name, int rows, int cols, double* values,
              const std::string& where) {
  std::istringstream in(line);
  std::string tag;
  in >> tag;
  if (tag != name)
    throw WeightsError(where + ": expected a '" + name + "' line, found '" + tag + "'");
  int r = -1, c = -1;
  in >> r;
  if (cols > 0) in >> c;
  if (in.fail() || r != rows || (cols > 0 && c != cols)) {
    std::ostringstream m;
    m << where << ": '" << name << "' has the wrong size (expected " << rows;
    if (cols > 0) m << " x " << cols;
    m << ")";
    throw WeightsError(m.str());
  }
  const int n = rows * (cols > 0 ? cols : 1);
  for (int i = 0; i < n; ++i) {
    std::string token;
    in >> token;
    if (in.fail()) throw WeightsError(where + ": '" + name + "' has too few numbers");
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(token.c_str(), &end);
    // strtod flags a subnormal result with ERANGE too; format_weights
    // writes subnormal weights, so only overflow and underflow to zero
    // are refused.
    const bool subnormal = v != 0 && std::fabs(v) < DBL_MIN;
    if (end == token.c_str() || *end != '\0' || (errno == ERANGE && !subnormal) ||
        !std::isfinite(v))
      throw WeightsError(where + ": '" + name + "' holds '" + token + "', not a finite number");
    values[i] = v;
  }
  std::string extra;
  if (in >> extra) throw WeightsError(where + ": '" + name + "' has too many numbers");
}

}  // namespace

Weights weights_of(const nasmc_state& state) {
  Weights w;
  std::memcpy(w.w_f, state.w_f, sizeof w.w_f);
  std::memcpy(w.w_g, state.w_g, sizeof w.w_g);
  std::memcpy(w.w_delta, state.w_delta, sizeof w.w_delta);
  return w;
}

void apply_weights(const Weights& w, nasmc_state* state) {
  std::memcpy(state->w_f, w.w_f, sizeof w.w_f);
  std::memcpy(state->w_g, w.w_g, sizeof w.w_g);
  std::memcpy(state->w_delta, w.w_delta, sizeof w.w_delta);
}

uint64_t fnv1a64(const std::string& bytes) {
  uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string format_weights(const Weights& w) {
  std::ostringstream body;
  body << std::setprecision(17);
  body << kMagic << ' ' << kVersion << '\n';
  body << "neurons " << NASMC_NEURONS << '\n';
  write_row(body, "w_f", &w.w_f[0][0], 2, NASMC_NEURONS);
  write_row(body, "w_g", w.w_g, 2, 0);
  write_row(body, "w_delta", &w.w_delta[0][0], 2, NASMC_NEURONS);
  const std::string text = body.str();
  char sum[32];
  std::snprintf(sum, sizeof sum, "%016llx", static_cast<unsigned long long>(fnv1a64(text)));
  return text + kChecksumTag + sum + '\n';
}

Weights parse_weights(const std::string& text, const std::string& where) {
  const std::size_t tag = text.rfind(std::string("\n") + kChecksumTag);
  if (tag == std::string::npos)
    throw WeightsError(where + ": no checksum line (truncated or not a weights file)");
  const std::string body = text.substr(0, tag + 1);
  std::string written = text.substr(tag + 1 + std::strlen(kChecksumTag));
  while (!written.empty() && (written.back() == '\n' || written.back() == '\r')) written.pop_back();
  char expected[32];
  std::snprintf(expected, sizeof expected, "%016llx",
                static_cast<unsigned long long>(fnv1a64(body)));
  if (written != expected)
    throw WeightsError(where + ": checksum mismatch (file says " + written + ", content gives " +
                       expected + "): the file is damaged or was edited");

  std::istringstream in(body);
  std::string line;
  std::getline(in, line);
  {
    std::istringstream head(line);
    std::string magic;
    int version = -1;
    head >> magic >> version;
    if (magic != kMagic) throw WeightsError(where + ": not a nasmc weights file");
    if (version != kVersion)
      throw WeightsError(where + ": format version " + std::to_string(version) +
                         ", this node reads " + std::to_string(kVersion));
  }
  std::getline(in, line);
  {
    std::istringstream n(line);
    std::string name;
    int neurons = -1;
    n >> name >> neurons;
    if (name != "neurons" || neurons != NASMC_NEURONS)
      throw WeightsError(where + ": written for " + std::to_string(neurons) +
                         " neurons, the controller has " + std::to_string(NASMC_NEURONS));
  }
  Weights w;
  std::getline(in, line);
  read_row(line, "w_f", 2, NASMC_NEURONS, &w.w_f[0][0], where);
  std::getline(in, line);
  read_row(line, "w_g", 2, 0, w.w_g, where);
  std::getline(in, line);
  read_row(line, "w_delta", 2, NASMC_NEURONS, &w.w_delta[0][0], where);
  return w;
}

void save_weights_file(const std::string& path, const Weights& w) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw WeightsError("cannot write '" + tmp + "': " + std::strerror(errno));
    out << format_weights(w);
    out.flush();
    if (!out) throw WeightsError("write to '" + tmp + "' failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    const std::string why = std::strerror(errno);
    std::remove(tmp.c_str());
    throw WeightsError("cannot rename '" + tmp + "' to '" + path + "': " + why);
  }
}

Weights load_weights_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw WeightsError("cannot open weights file '" + path + "': " + std::strerror(errno));
  std::ostringstream text;
  text << in.rdbuf();
  return parse_weights(text.str(), "weights file '" + path + "'");
}

}  // namespace nasmc_node
