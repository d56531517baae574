// The tools around the telemetry: the Java classes lcm-spy decodes with,
// lcm-spy itself under Xvfb, and nasmc-plot on a log written by lcm-logger.
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "nasmc/telemetry.hpp"
#include "nasmc_telemetry_t.h"
#include "telemetry_test_support.hpp"

extern char** environ;

namespace {

const std::string kSource = NASMC_SOURCE_DIR;
const std::string kJar = NASMC_LCM_JAR;
const std::string kWork = NASMC_TEST_WORK_DIR;
const std::string kLcmJar = "/usr/share/java/lcm.jar";

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

long file_size(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long>(st.st_size) : -1;
}

// Runs a shell command, output to `log`; returns the exit status.
int run(const std::string& command, const std::string& log) {
  const std::string full = "(" + command + ") >" + log + " 2>&1";
  const int status = std::system(full.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

void make_work_dir(const std::string& name, std::string* dir) {
  *dir = kWork + "/" + name;
  ASSERT_EQ(run("rm -rf '" + *dir + "' && mkdir -p '" + *dir + "'", "/dev/null"), 0);
}

std::vector<uint8_t> encode(const nasmc_telemetry_t& m) {
  std::vector<uint8_t> wire(static_cast<std::size_t>(nasmc_telemetry_t_encoded_size(&m)));
  nasmc_telemetry_t_encode(wire.data(), 0, static_cast<int>(wire.size()), &m);
  return wire;
}

// "name value" lines -> map.
std::map<std::string, std::string> parse_pairs(const std::string& text) {
  std::map<std::string, std::string> out;
  std::istringstream in(text);
  std::string name, value;
  while (in >> name >> value) out[name] = value;
  return out;
}

TEST(TelemetryJava, JarClassesDecodeACapturedMessageWithTheSameFingerprint) {
  ASSERT_GT(file_size(kJar), 0) << kJar;
  std::string dir;
  ASSERT_NO_FATAL_FAILURE(make_work_dir("java", &dir));
  nasmc_test::ClosedLoop loop;
  ASSERT_TRUE(loop.ok());
  nasmc_test::StepSnapshot s{};
  for (int k = 0; k < 60; ++k) s = loop.step();
  nasmc_telemetry_t m{};
  nasmc::fill_telemetry_message(1700000000123456, 59, s.controller, s.input, s.output, 0.000321, 7,
                                &m);
  const std::vector<uint8_t> wire = encode(m);
  {
    std::ofstream out(dir + "/captured.bin", std::ios::binary);
    out.write(reinterpret_cast<const char*>(wire.data()),
              static_cast<std::streamsize>(wire.size()));
  }
  const std::string classpath = kLcmJar + ":" + kJar + ":" + dir;
  ASSERT_EQ(run("javac -nowarn -cp " + classpath + " -d " + dir + " " + kSource +
                    "/test/telemetry/DecodeTelemetry.java",
                dir + "/javac.log"),
            0)
      << read_file(dir + "/javac.log");
  ASSERT_EQ(run("java -cp " + classpath + " DecodeTelemetry " + dir + "/captured.bin",
                dir + "/decoded.txt"),
            0)
      << read_file(dir + "/decoded.txt");
  auto fields = parse_pairs(read_file(dir + "/decoded.txt"));

  // The fingerprint leads the encoded message, big-endian.
  uint64_t wire_fingerprint = 0;
  for (int i = 0; i < 8; ++i) wire_fingerprint = (wire_fingerprint << 8) | wire[i];
  EXPECT_EQ(std::strtoull(fields["fingerprint"].c_str(), nullptr, 16), wire_fingerprint);

  EXPECT_EQ(fields["utime"], "1700000000123456");
  EXPECT_EQ(fields["sequence"], "59");
  EXPECT_EQ(fields["mode"], std::to_string(NASMC_NASMC));
  EXPECT_EQ(fields["status"], std::to_string(m.status));
  EXPECT_EQ(fields["controller_steps"], std::to_string(m.controller_steps));
  EXPECT_EQ(fields["dropped"], "7");
  // Java prints the shortest decimal that reads back as the same double.
  auto same = [&](const std::string& name, double value) {
    ASSERT_EQ(fields.count(name), 1u) << name;
    EXPECT_EQ(std::strtod(fields[name].c_str(), nullptr), value) << name;
  };
  same("step_time", m.step_time);
  EXPECT_EQ(fields["delay_steps"], std::to_string(m.delay_steps));
  same("reference_rate", m.reference_rate);
  same("reference_lag", m.reference_lag);
  for (int i = 0; i < 3; ++i) same("pose" + std::to_string(i), m.pose[i]);
  for (int i = 0; i < 2; ++i) {
    const std::string n = std::to_string(i);
    same("x" + n, m.x[i]);
    same("x_ref" + n, m.x_ref[i]);
    same("S" + n, m.S[i]);
    same("u" + n, m.u[i]);
    same("u_delta" + n, m.u_delta[i]);
    same("Wg" + n, m.Wg[i]);
    same("max_accel" + n, m.max_accel[i]);
    same("accel_limit" + n, m.accel_limit[i]);
    for (int j = 0; j < NASMC_NEURONS; ++j) {
      same("Wf" + n + "_" + std::to_string(j), m.Wf[i][j]);
      same("Wdelta" + n + "_" + std::to_string(j), m.Wdelta[i][j]);
    }
  }
}

// Publishes closed-loop telemetry at about 20 Hz until stopped.
class BackgroundTelemetry {
 public:
  BackgroundTelemetry(const std::string& url, const std::string& channel) {
    nasmc::TelemetryOptions options;
    options.url = url;
    options.channel = channel;
    publisher_.reset(new nasmc::TelemetryPublisher(options));
    thread_ = std::thread([this] {
      nasmc_test::ClosedLoop loop;
      for (int64_t k = 0; !stop_.load(); ++k) {
        const auto s = loop.step();
        publisher_->publish(nasmc::wall_clock_utime(), s.controller, s.input, s.output, 0.0);
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    });
  }
  ~BackgroundTelemetry() {
    stop_.store(true);
    thread_.join();
  }
  uint64_t sent() const { return publisher_->sent(); }

 private:
  std::unique_ptr<nasmc::TelemetryPublisher> publisher_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

TEST(TelemetryJava, LcmSpyStartsWithTheJarUnderXvfbWithoutErrors) {
  std::string dir;
  ASSERT_NO_FATAL_FAILURE(make_work_dir("spy", &dir));
  const std::string url = nasmc_test::test_url(7695);
  BackgroundTelemetry telemetry(url, nasmc_test::unique_channel("SPY"));
  // Inside one xvfb-run: start the spy, let it run, take a screenshot,
  // and check that it is still alive before stopping it.
  const std::string script = dir + "/spy.sh";
  {
    std::ofstream out(script);
    out << "NASMC_LCMTYPES_JAR='" << kJar << "' '" << kSource << "/scripts/nasmc-spy' --lcm-url='"
        << url << "' &\n"
        << "pid=$!\n"
        << "sleep 6\n"
        << "import -window root '" << dir << "/spy.png' || true\n"
        << "if kill -0 $pid 2>/dev/null; then echo SPY_ALIVE; kill $pid; fi\n"
        << "wait $pid 2>/dev/null\n"
        << "exit 0\n";
  }
  const int status = run("timeout 60 xvfb-run -a -s '-screen 0 1280x800x24' sh '" + script + "'",
                         dir + "/spy.log");
  const std::string log = read_file(dir + "/spy.log");
  EXPECT_EQ(status, 0) << log;
  EXPECT_NE(log.find("SPY_ALIVE"), std::string::npos) << log;
  EXPECT_EQ(log.find("Exception"), std::string::npos) << log;
  EXPECT_EQ(log.find("Error"), std::string::npos) << log;
  EXPECT_NE(log.find("Found 1 LCM types"), std::string::npos) << log;
  EXPECT_GT(file_size(dir + "/spy.png"), 0);
  EXPECT_GT(telemetry.sent(), 50u);
}

// One column of nasmc-plot --dump, by header name.
class DumpTable {
 public:
  explicit DumpTable(const std::string& text) {
    std::istringstream in(text);
    std::string line;
    if (std::getline(in, line)) header_ = split(line);
    while (std::getline(in, line))
      if (!line.empty()) rows_.push_back(split(line));
  }
  std::size_t rows() const { return rows_.size(); }
  bool has(const std::string& column) const { return index(column) >= 0; }
  const std::string& text(std::size_t row, const std::string& column) const {
    return rows_.at(row).at(static_cast<std::size_t>(index(column)));
  }
  double number(std::size_t row, const std::string& column) const {
    return std::strtod(text(row, column).c_str(), nullptr);
  }

 private:
  static std::vector<std::string> split(const std::string& line) {
    std::vector<std::string> out;
    std::istringstream in(line);
    std::string cell;
    while (std::getline(in, cell, '\t')) out.push_back(cell);
    return out;
  }
  int index(const std::string& column) const {
    for (std::size_t i = 0; i < header_.size(); ++i)
      if (header_[i] == column) return static_cast<int>(i);
    return -1;
  }
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

TEST(TelemetryPlot, PlotToolTurnsALoggerLogIntoPngsAndReadsBackTheData) {
  std::string dir;
  ASSERT_NO_FATAL_FAILURE(make_work_dir("plot", &dir));
  const std::string url = nasmc_test::test_url(7696);
  const std::string channel = nasmc_test::unique_channel("PLOT");
  const std::string log = dir + "/run.lcmlog";

  // lcm-logger in the background, as telemetry.launch runs it.
  pid_t logger = 0;
  {
    std::vector<std::string> args = {"lcm-logger",           "-q", "-f", "--lcm-url=" + url,
                                     "--channel=" + channel, log};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(&a[0]);
    argv.push_back(nullptr);
    ASSERT_EQ(posix_spawnp(&logger, "lcm-logger", nullptr, nullptr, argv.data(), environ), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  // Two controllers on one channel, as nasmc_sim --lcm sends a comparison.
  constexpr int kStepsPerRun = 250;
  struct Logged {
    int mode;
    nasmc_telemetry_t message;
  };
  std::vector<Logged> logged;
  for (nasmc_controller_type type : {NASMC_NASMC, NASMC_SMC}) {
    nasmc::TelemetryOptions options;
    options.url = url;
    options.channel = channel;
    nasmc::TelemetryPublisher publisher(options);
    ASSERT_TRUE(publisher.ok());
    nasmc_test::ClosedLoop loop(type);
    ASSERT_TRUE(loop.ok());
    for (int k = 0; k < kStepsPerRun; ++k) {
      const auto s = loop.step();
      const int64_t utime = 1700000000000000 + k * 100000;
      nasmc_telemetry_t m{};
      nasmc::fill_telemetry_message(utime, k, s.controller, s.input, s.output, 1e-5, 0, &m);
      logged.push_back({type, m});
      ASSERT_TRUE(publisher.publish(utime, s.controller, s.input, s.output, 1e-5));
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // flush: 100 ms
  ::kill(logger, SIGINT);
  int logger_status = 0;
  ::waitpid(logger, &logger_status, 0);
  ASSERT_GT(file_size(log), 0);

  const std::string out = dir + "/png";
  ASSERT_EQ(run("/usr/bin/python3 '" + kSource + "/scripts/nasmc-plot' --out '" + out +
                    "' --dump '" + dir + "/dump.tsv' '" + log + "'",
                dir + "/plot.log"),
            0)
      << read_file(dir + "/plot.log");
  const std::string printed = read_file(dir + "/plot.log");
  for (const char* png :
       {"fig3_speeds_nasmc.png", "fig3_speeds_smc.png", "fig4_path.png", "fig5_error_norm.png",
        "sliding_surfaces.png", "weights_nasmc.png", "weights_smc.png"}) {
    const std::string path = out + "/" + png;
    EXPECT_GT(file_size(path), 10000) << path << "\n" << printed;
    EXPECT_NE(printed.find(path), std::string::npos) << "path not printed: " << path;
  }

  DumpTable table(read_file(dir + "/dump.tsv"));
  ASSERT_EQ(table.rows(), logged.size());
  for (const char* column : {"run", "channel", "sequence", "S0", "Wf1_4"})
    ASSERT_TRUE(table.has(column)) << column;
  for (std::size_t r = 0; r < logged.size(); ++r) {
    const nasmc_telemetry_t& m = logged[r].message;
    EXPECT_EQ(table.text(r, "run"), logged[r].mode == NASMC_NASMC ? "nasmc" : "smc");
    EXPECT_EQ(table.text(r, "channel"), channel);
    EXPECT_EQ(table.number(r, "sequence"), m.sequence);
    EXPECT_EQ(table.number(r, "utime"), m.utime);
    EXPECT_EQ(table.number(r, "mode"), m.mode);
    for (int i = 0; i < 2; ++i) {
      const std::string n = std::to_string(i);
      EXPECT_EQ(table.number(r, "S" + n), m.S[i]) << r;
      EXPECT_EQ(table.number(r, "x" + n), m.x[i]) << r;
      EXPECT_EQ(table.number(r, "u" + n), m.u[i]) << r;
      EXPECT_EQ(table.number(r, "pose_error" + n), m.pose_error[i]) << r;
      EXPECT_EQ(table.number(r, "point" + n), m.point[i]) << r;
      for (int j = 0; j < NASMC_NEURONS; ++j)
        EXPECT_EQ(table.number(r, "Wf" + n + "_" + std::to_string(j)), m.Wf[i][j]) << r;
    }
  }
}

TEST(TelemetryPlot, LiveModeReadsARunningPublisherFromTheNetwork) {
  std::string dir;
  ASSERT_NO_FATAL_FAILURE(make_work_dir("live", &dir));
  const std::string url = nasmc_test::test_url(7697);
  const std::string channel = nasmc_test::unique_channel("LIVE");
  BackgroundTelemetry telemetry(url, channel);
  ASSERT_EQ(run("env -u DISPLAY /usr/bin/python3 '" + kSource +
                    "/scripts/nasmc-plot' --live --duration 3 --lcm-url '" + url + "' --channel '" +
                    channel + "' --out '" + dir + "/png' --dump '" + dir + "/dump.tsv'",
                dir + "/live.log"),
            0)
      << read_file(dir + "/live.log");
  DumpTable table(read_file(dir + "/dump.tsv"));
  // About 20 Hz for 3 s.
  ASSERT_GE(table.rows(), 30u) << read_file(dir + "/live.log");
  for (std::size_t r = 1; r < table.rows(); ++r)
    EXPECT_EQ(table.number(r, "sequence"), table.number(r - 1, "sequence") + 1) << "row " << r;
  EXPECT_GT(file_size(dir + "/png/fig5_error_norm.png"), 10000);
}

#ifdef NASMC_SIM_EXECUTABLE
std::vector<std::string> split_csv(const std::string& line) {
  std::vector<std::string> out;
  std::istringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) out.push_back(cell);
  return out;
}

TEST(TelemetryPlot, PlotToolReadsTheSimulatorCsv) {
  std::string dir;
  ASSERT_NO_FATAL_FAILURE(make_work_dir("csv", &dir));
  const std::string csv = dir + "/sim.csv";
  ASSERT_EQ(run(std::string("'") + NASMC_SIM_EXECUTABLE + "' --scenario '" + kSource +
                    "/config/scenarios/pentagon_nominal.yaml' "
                    "--controller all --csv '" +
                    csv + "'",
                dir + "/sim.log"),
            0)
      << read_file(dir + "/sim.log");
  ASSERT_EQ(run("/usr/bin/python3 '" + kSource + "/scripts/nasmc-plot' --out '" + dir +
                    "/png' --dump '" + dir + "/dump.tsv' '" + csv + "'",
                dir + "/plot.log"),
            0)
      << read_file(dir + "/plot.log");
  for (const char* png : {"fig3_speeds_nasmc.png", "fig3_speeds_pid.png", "fig4_path.png",
                          "fig5_error_norm.png", "sliding_surfaces.png"})
    EXPECT_GT(file_size(dir + "/png/" + png), 10000) << png;

  std::istringstream lines(read_file(csv));
  std::string line;
  std::getline(lines, line);
  const std::vector<std::string> header = split_csv(line);
  auto column = [&](const std::string& name) {
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
    ADD_FAILURE() << "no CSV column " << name;
    return std::size_t{0};
  };
  const std::size_t c_controller = column("controller");
  const std::size_t c_s_lin = column("s_lin");
  const std::size_t c_point_y = column("point_y");
  const std::size_t c_error = column("position_error");
  const std::size_t c_limit_lin = column("accel_limit_lin");
  const std::size_t c_limit_ang = column("accel_limit_ang");
  const std::size_t c_delay = column("delay_steps");
  DumpTable table(read_file(dir + "/dump.tsv"));
  std::size_t r = 0;
  for (; std::getline(lines, line); ++r) {
    const std::vector<std::string> cells = split_csv(line);
    ASSERT_EQ(cells.size(), header.size()) << r;
    // the firmware model in effect: limits within (0, max_accel], a whole delay
    const double limit_lin = std::strtod(cells[c_limit_lin].c_str(), nullptr);
    const double limit_ang = std::strtod(cells[c_limit_ang].c_str(), nullptr);
    EXPECT_TRUE(limit_lin > 0.0 && limit_lin <= 1.0) << r << ": " << limit_lin;
    EXPECT_TRUE(limit_ang > 0.0 && limit_ang <= 5.0) << r << ": " << limit_ang;
    const int delay = std::atoi(cells[c_delay].c_str());
    EXPECT_EQ(cells[c_delay], std::to_string(delay)) << r;
    EXPECT_TRUE(delay >= 0 && delay <= NASMC_MAX_DELAY_STEPS) << r << ": " << delay;
    ASSERT_LT(r, table.rows());
    EXPECT_EQ(table.text(r, "run"), cells[c_controller]) << r;
    EXPECT_EQ(table.number(r, "S0"), std::strtod(cells[c_s_lin].c_str(), nullptr)) << r;
    EXPECT_EQ(table.number(r, "point1"), std::strtod(cells[c_point_y].c_str(), nullptr)) << r;
    EXPECT_EQ(table.number(r, "position_error"), std::strtod(cells[c_error].c_str(), nullptr)) << r;
  }
  EXPECT_EQ(r, table.rows());
  EXPECT_GT(r, 1000u);
}
#endif

}  // namespace
