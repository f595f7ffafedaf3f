// insd-calibrate run as a program: the exit codes docs/calibration.md gives (0 a table was
// written, 1 the data were refused or could not be read, 2 a usage error), stdout holding only
// the TOML, --output, and --plot writing a PNG (gnuplot) of the fit.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <toml++/toml.h>

#include "insd/config/service_config.hpp"
#include "../e2e/run_process.hpp"

namespace {

namespace fs = std::filesystem;

std::string env(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr) throw std::runtime_error(std::string(name) + " is not set (run through ctest)");
  return v;
}

std::string tool() {
  const char* wrapper = std::getenv("INSD_TEST_EXEC_WRAPPER");
  return (wrapper != nullptr ? std::string(wrapper) + " " : std::string()) + env("INSD_BIN_DIR") + "/insd-calibrate";
}

std::string broad(const std::string& trial) { return env("INSD_DATA_DIR") + "/broad/" + trial; }

std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Result {
  int exit_code = -1;
  std::string out, err;
};

class InsdCalibrate : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("insd-calibrate-cli-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs insd-calibrate with `args` (a shell word list), stdout and stderr kept apart.
  Result run(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string command = tool() + " " + args + " >" + out.string() + " 2>" + err.string();
    const int status = std::system(command.c_str());
    Result r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = read_file(out);
    r.err = read_file(err);
    return r;
  }

  fs::path dir_;
};

TEST_F(InsdCalibrate, UsageErrorsExitTwoWithTheUsage) {
  for (const std::string& args : {std::string(""), std::string("compass --dataset x"), std::string("mag"),
                                 std::string("mag --dataset a --config b"), std::string("mag --dataset a --bogus 1"),
                                 std::string("mag --dataset a --from-s soon"), std::string("gyro --dataset a --plot p.png"),
                                 std::string("mag --dataset a --model 4d"), std::string("mag --dataset")}) {
    const Result r = run(args);
    EXPECT_EQ(r.exit_code, 2) << "insd-calibrate " << args << "\n" << r.err;
    EXPECT_NE(r.err.find("usage: insd-calibrate"), std::string::npos) << args;
    EXPECT_TRUE(r.out.empty()) << args;
  }
}

TEST_F(InsdCalibrate, DataThatCannotBeReadExitOne) {
  const Result r = run("mag --dataset " + (dir_ / "no-such-data-set").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(r.out.empty());
  EXPECT_NE(r.err.find("insd-calibrate:"), std::string::npos) << r.err;
}

TEST_F(InsdCalibrate, RefusedDataExitOneSayingWhatToDoDifferently) {
  // BROAD trial 06 is turned fast by hand: no gyro bias can come out of its first minute.
  const Result r = run("gyro --dataset " + broad("06_undisturbed_fast_rotation_A") + " --to-s 60");
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_TRUE(r.out.empty()) << "nothing on stdout when nothing is written";
  EXPECT_NE(r.err.find("refused"), std::string::npos) << r.err;
}

TEST_F(InsdCalibrate, AWrittenTableExitsZeroAndIsTheOnlyThingOnStdout) {
  const Result r = run("mag --dataset " + broad("02_undisturbed_slow_rotation_B") + " --to-s 120");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("[source.calibration]\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mag_offset_uT = ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mag_soft_iron = [["), std::string::npos) << r.out;
  std::istringstream lines(r.out);
  for (std::string line; std::getline(lines, line);) {
    EXPECT_TRUE(line.empty() || line[0] == '#' || line[0] == '[' || line.find(" = ") != std::string::npos)
        << "not TOML: " << line;
  }
  EXPECT_NE(r.err.find("residual"), std::string::npos) << "the quality report goes to stderr";
  // The table pastes under a [[source]] and validates against the runtime's options.
  insd::loader::PluginLoader loader;
  const auto cfg = insd::config::parse_service_config("[[source]]\nplugin = \"sim\"\n" + r.out, "pasted.toml", loader);
  EXPECT_TRUE(cfg.config) << insd::config::format_issues(cfg.issues);

  // --output: the same table in the file, nothing on stdout.
  const fs::path table = dir_ / "mag.toml";
  const Result o = run("mag --dataset " + broad("02_undisturbed_slow_rotation_B") + " --to-s 120 --output " + table.string());
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(o.out.empty());
  EXPECT_EQ(read_file(table), r.out);
  EXPECT_NE(o.err.find("calibration written to " + table.string()), std::string::npos) << o.err;
}

TEST_F(InsdCalibrate, PlotWritesAPngOfTheFit) {
  const fs::path png = dir_ / "fit.png";
  const Result r = run("mag --dataset " + broad("02_undisturbed_slow_rotation_B") + " --to-s 120 --plot " + png.string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("plot written to " + png.string()), std::string::npos) << r.err;
  const std::string bytes = read_file(png);
  ASSERT_GT(bytes.size(), 20000u) << "six panels of points and outlines";
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  // The image header: 1500 x 1000 pixels, as mag_plot.cpp asks of gnuplot.
  auto be32 = [&](std::size_t at) {
    return (static_cast<unsigned>(static_cast<unsigned char>(bytes[at])) << 24) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 1])) << 16) |
           (static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 2])) << 8) |
           static_cast<unsigned>(static_cast<unsigned char>(bytes[at + 3]));
  };
  EXPECT_EQ(bytes.substr(12, 4), "IHDR");
  EXPECT_EQ(be32(16), 1500u);
  EXPECT_EQ(be32(20), 1000u);
}

TEST_F(InsdCalibrate, APlotThatCannotBeWrittenExitsOne) {
  const Result r = run("mag --dataset " + broad("02_undisturbed_slow_rotation_B") + " --to-s 120 --plot " +
                       (dir_ / "no-such-folder" / "fit.png").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NE(r.err.find("gnuplot failed"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cannot open file"), std::string::npos) << "gnuplot's own message, on stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << "gnuplot printed " << r.out.size() << " bytes (its PNG) on stdout";
}

TEST_F(InsdCalibrate, TheDefaultConfigsCalibrationIsWhatTheSimulatedDanceGives) {
  // config/default.toml's [source.calibration] names the command that made it; run it again.
  const std::string source_dir = env("INSD_SOURCE_DIR");
  const Result r = run("mag --config " + source_dir + "/tools/insd-calibrate/sim-calibration-dance.toml --duration 128 "
                       "--field-uT 29.49");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const toml::table fitted = toml::parse(r.out);
  const toml::table config = toml::parse_file(source_dir + "/config/default.toml");
  const toml::table* committed = config["source"][0]["calibration"].as_table();
  ASSERT_NE(committed, nullptr);
  for (const char* key : {"mag_offset_uT", "mag_soft_iron"}) {
    const toml::array* a = fitted["source"]["calibration"][key].as_array();
    const toml::array* b = (*committed)[key].as_array();
    ASSERT_TRUE(a != nullptr && b != nullptr) << key;
    std::ostringstream fa, fb;
    fa << *a;
    fb << *b;
    EXPECT_EQ(fa.str(), fb.str()) << key << ": config/default.toml is not what the dance gives";
  }
}

TEST_F(InsdCalibrate, CtrlCEndsALiveRecordingAndTheFitGoesOn) {
  // The dance at 8 times real time (16 s), interrupted after 3 s: the tool ends the recording on
  // SIGINT and fits (or refuses, saying why) what it has; the signal does not kill it.
  std::ifstream in(env("INSD_SOURCE_DIR") + "/tools/insd-calibrate/sim-calibration-dance.toml");
  std::ostringstream text;
  text << in.rdbuf();
  std::string config = text.str();
  const std::string max_speed = "speed = \"max\"";
  const std::size_t at = config.find(max_speed);
  ASSERT_NE(at, std::string::npos);
  config.replace(at, max_speed.size(), "speed = 8.0");
  const fs::path path = dir_ / "dance-8x.toml";
  std::ofstream(path) << config;

  const double scale = insd::test::time_scale();
  const insd::test::ProcessResult r = insd::test::run_process(
      {env("INSD_BIN_DIR") + "/insd-calibrate", "mag", "--config", path.string(), "--duration", "128",
       "--field-uT", "29.49"},
      3.0 * scale);
  EXPECT_TRUE(r.exit_code == 0 || r.exit_code == 1) << "exit " << r.exit_code << "\n" << r.output;
  EXPECT_EQ(r.output.find("the source stopped with an error"), std::string::npos) << r.output;
  EXPECT_LT(r.seconds_after_signal, 5.0 * scale) << "the recording did not end at the signal";
}

}  // namespace
