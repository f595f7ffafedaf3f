#include "insd/config/service_config.hpp"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "test_text.hpp"

namespace fs = std::filesystem;
using insd::config::Issue;
using insd::config::LoadResult;
using insd::config::test::all;
using insd::config::test::line_of;
using insd::loader::PluginLoader;

namespace {

const std::string kPluginDir = INSD_TEST_PLUGIN_DIR;
constexpr const char* kFile = "config/test.toml";

LoadResult parse(const std::string& text) {
  PluginLoader loader{{kPluginDir}};
  return insd::config::parse_service_config(text, kFile, loader);
}

// A config that must fail with exactly one issue.
Issue only_issue(const std::string& text) {
  const LoadResult r = parse(text);
  EXPECT_FALSE(r.config.has_value());
  EXPECT_EQ(r.issues.size(), 1u) << all(r.issues);
  return r.issues.empty() ? Issue{} : r.issues.front();
}

const std::string kMinimal = "[[source]]\nplugin = \"test_source\"\ndevice = \"/dev/null\"\n";

}  // namespace

TEST(ServiceConfig, FullConfigWithSeveralSourcesAndSinksParses) {
  const std::string text = R"(
[runtime]
rate_hz = 200
priority = 70
cpu = 1
lock_memory = false
mode = "lockstep"
log_level = "debug"
diagnostics_period_s = 2

[[source]]
plugin = "test_source"
name = "imu"
device = "/dev/i2c-1"
rate_hz = 400
mounting = [0, 0, 90]
ring_capacity = 2048
priority = 60
cpu = 2
required = false

[source.calibration]
mag_offset_uT = [12.1, -8.4, 20.3]
mag_soft_iron = [[0.98, 0.01, 0.0], [0.01, 1.03, 0.0], [0.0, 0.0, 0.99]]
gyro_bias_rad_s = [0.002, -0.001, 0.0005]
accel_scale = [1, 1.01, 0.99]

[[source]]
plugin = "test_source"
device = "/dev/ttyAMA0"
chip = "bmi088"

[estimator]
primary = "test_estimator"
fallback = "test_fallback"
declination_deg = 2.5
vehicle = "multirotor"

[estimator.supervisor]
disagreement_deg = 20
recovery_s = 10

[estimator.test_estimator]
gain = 2

[[sink]]
plugin = "test_sink"
path = "/tmp/a.csv"

[[sink]]
plugin = "test_sink"
name = "second"
ring_capacity = 256
)";
  const LoadResult r = parse(text);
  ASSERT_TRUE(r.config.has_value()) << all(r.issues);
  const insd::config::ServiceConfig& c = *r.config;
  EXPECT_EQ(c.path, kFile);
  EXPECT_EQ(c.runtime.rate_hz, 200.0);
  EXPECT_EQ(c.runtime.priority, 70);
  EXPECT_EQ(c.runtime.cpu, 1);
  EXPECT_FALSE(c.runtime.lock_memory);
  EXPECT_EQ(c.runtime.mode, "lockstep");
  EXPECT_EQ(c.runtime.log_level, "debug");
  EXPECT_EQ(c.runtime.diagnostics_period_s, 2.0);

  ASSERT_EQ(c.sources.size(), 2u);
  const auto& imu = c.sources[0];
  EXPECT_EQ(imu.plugin, "test_source");
  EXPECT_EQ(imu.name, "imu");
  EXPECT_EQ(imu.options["device"].value<std::string>(), "/dev/i2c-1");
  EXPECT_EQ(imu.options["rate_hz"].value<double>(), 400.0);
  EXPECT_EQ(imu.options["chip"].value<std::string>(), "mpu9250");  // plugin default
  EXPECT_FALSE(imu.options.contains("plugin"));  // generic keys stay out of the plugin's table
  EXPECT_FALSE(imu.options.contains("calibration"));
  EXPECT_EQ(imu.mounting_deg, (insd::Vec3{0, 0, 90}));
  EXPECT_EQ(imu.ring_capacity, 2048u);
  EXPECT_EQ(imu.priority, 60);
  EXPECT_EQ(imu.cpu, 2);
  EXPECT_FALSE(imu.required);
  EXPECT_EQ(imu.calibration.mag_offset_uT, (insd::Vec3{12.1, -8.4, 20.3}));
  EXPECT_EQ(imu.calibration.mag_soft_iron[1], (insd::Vec3{0.01, 1.03, 0.0}));
  EXPECT_EQ(imu.calibration.gyro_bias_rad_s, (insd::Vec3{0.002, -0.001, 0.0005}));
  EXPECT_EQ(imu.calibration.accel_offset_m_s2, (insd::Vec3{0, 0, 0}));
  EXPECT_EQ(imu.calibration.accel_scale, (insd::Vec3{1, 1.01, 0.99}));

  const auto& gps = c.sources[1];
  EXPECT_EQ(gps.name, "test_source");  // default: the plugin name
  EXPECT_EQ(gps.options["chip"].value<std::string>(), "bmi088");
  EXPECT_EQ(gps.ring_capacity, 1024u);
  EXPECT_TRUE(gps.required);
  EXPECT_EQ(gps.calibration.mag_soft_iron[2], (insd::Vec3{0, 0, 1}));

  EXPECT_EQ(c.estimator.primary, "test_estimator");
  EXPECT_EQ(c.estimator.fallback, "test_fallback");
  EXPECT_EQ(c.estimator.declination_deg, 2.5);
  EXPECT_EQ(c.estimator.vehicle, insd::VehicleKind::kMultirotor);
  EXPECT_EQ(c.estimator.primary_options["gain"].value<double>(), 2.0);
  EXPECT_EQ(c.estimator.primary_options["mode"].value<std::string>(), "fast");
  EXPECT_EQ(c.estimator.fallback_options["gain"].value<double>(), 0.5);  // all defaults
  EXPECT_EQ(c.estimator.supervisor.disagreement_deg, 20.0);
  EXPECT_EQ(c.estimator.supervisor.recovery_s, 10.0);
  EXPECT_EQ(c.estimator.supervisor.max_update_us, 2000.0);

  ASSERT_EQ(c.sinks.size(), 2u);
  EXPECT_EQ(c.sinks[0].name, "test_sink");
  EXPECT_EQ(c.sinks[0].options["path"].value<std::string>(), "/tmp/a.csv");
  EXPECT_EQ(c.sinks[0].ring_capacity, 4096u);
  EXPECT_EQ(c.sinks[1].name, "second");
  EXPECT_EQ(c.sinks[1].options["path"].value<std::string>(), "out.csv");
  EXPECT_EQ(c.sinks[1].ring_capacity, 256u);
}

TEST(ServiceConfig, RuntimeDefaultsWhenTheSectionIsAbsent) {
  const LoadResult r = parse(kMinimal);
  ASSERT_TRUE(r.config.has_value()) << all(r.issues);
  EXPECT_EQ(r.config->runtime.rate_hz, 100.0);
  EXPECT_EQ(r.config->runtime.priority, 80);
  EXPECT_EQ(r.config->runtime.mode, "auto");
  EXPECT_TRUE(r.config->runtime.lock_memory);
}

TEST(ServiceConfig, MissingEstimatorMeansNoEstimatorAndNoSinkIsAllowed) {
  const LoadResult r = parse(kMinimal);
  ASSERT_TRUE(r.config.has_value()) << all(r.issues);
  EXPECT_TRUE(r.config->estimator.primary.empty());
  EXPECT_TRUE(r.config->estimator.fallback.empty());
  EXPECT_TRUE(std::isnan(r.config->estimator.declination_deg));
  EXPECT_FALSE(r.config->estimator.vehicle.has_value());  // then the first source says
  EXPECT_TRUE(r.config->sinks.empty());
}

TEST(ServiceConfig, AnUnknownVehicleNamesItsLineAndTheChoices) {
  const std::string text = kMinimal + "\n[estimator]\nprimary = \"test_estimator\"\nvehicle = \"quadcopter\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "vehicle"));
  EXPECT_EQ(i.key, "vehicle");
  EXPECT_NE(i.message.find("multirotor"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("ground"), std::string::npos) << i.message;
}

TEST(ServiceConfig, TomlSyntaxErrorIsOneIssueWithItsLineAndColumn) {
  const std::string text = kMinimal + "rate_hz = = 5\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.file, kFile);
  EXPECT_EQ(i.line, line_of(text, "rate_hz = ="));
  EXPECT_GT(i.column, 1);
  EXPECT_NE(i.message.find("TOML syntax error"), std::string::npos) << i.message;
}

TEST(ServiceConfig, RuntimeValueOutOfRangeNamesFileLineSectionAndKey) {
  const std::string text = "[runtime]\npriority = 80\nrate_hz = 5000\n" + kMinimal;
  const Issue i = only_issue(text);
  EXPECT_EQ(i.format(),
            std::string{kFile} + ":3:11: [runtime] rate_hz: must be in [1, 2000], got 5000");
}

TEST(ServiceConfig, UnknownKeyInASourceListsPluginAndGenericKeys) {
  const std::string text = kMinimal + "mountng = [0, 0, 0]\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "mountng"));
  EXPECT_EQ(i.where, "[source.0]");
  EXPECT_EQ(i.key, "mountng");
  EXPECT_NE(i.message.find("did you mean \"mounting\"?"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("\"rate_hz\""), std::string::npos) << i.message;      // the plugin's
  EXPECT_NE(i.message.find("\"ring_capacity\""), std::string::npos) << i.message;  // generic
}

TEST(ServiceConfig, WrongTypeInAPluginOption) {
  const std::string text = kMinimal + "enabled = \"yes\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "enabled"));
  EXPECT_EQ(i.key, "enabled");
  EXPECT_NE(i.message.find("expected a boolean"), std::string::npos) << i.message;
}

TEST(ServiceConfig, BadEnumInAPluginOption) {
  const std::string text = kMinimal + "chip = \"icm2094\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "chip"));
  EXPECT_NE(i.message.find("did you mean \"icm20948\"?"), std::string::npos) << i.message;
}

TEST(ServiceConfig, WrongArrayLengthInCalibration) {
  const std::string text = kMinimal + "\n[source.calibration]\ngyro_bias_rad_s = [0.0, 0.0]\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "gyro_bias_rad_s"));
  EXPECT_EQ(i.where, "[source.0.calibration]");
  EXPECT_EQ(i.key, "gyro_bias_rad_s");
  EXPECT_NE(i.message.find("must have 3 elements, got 2"), std::string::npos) << i.message;
}

TEST(ServiceConfig, MissingRequiredPluginOptionIsReportedAtItsSource) {
  const std::string text =
      kMinimal + "\n[[source]]\nplugin = \"test_source\"\nrate_hz = 50\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "\n[[source]]\nplugin = \"test_source\"\nrate_hz") + 1);
  EXPECT_EQ(i.where, "[source.1]");
  EXPECT_EQ(i.key, "device");
  EXPECT_NE(i.message.find("missing required key"), std::string::npos) << i.message;
}

TEST(ServiceConfig, MissingPluginKeyIsReported) {
  const std::string text = "[[source]]\ndevice = \"/dev/null\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, 1);
  EXPECT_EQ(i.key, "plugin");
  EXPECT_NE(i.message.find("missing required key"), std::string::npos) << i.message;
}

TEST(ServiceConfig, UnknownPluginCarriesTheLoadersMessage) {
  const std::string text = "[[source]]\ndevice = \"x\"\nplugin = \"test_sourc\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "plugin"));
  EXPECT_EQ(i.key, "plugin");
  EXPECT_NE(i.message.find("plugin 'test_sourc' not found"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find(kPluginDir), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("did you mean 'test_source'?"), std::string::npos) << i.message;
}

TEST(ServiceConfig, PluginOfTheWrongKindIsRefused) {
  const std::string text = "[[source]]\nplugin = \"test_sink\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "plugin"));
  EXPECT_NE(i.message.find("is a sink plugin, not a source plugin"), std::string::npos)
      << i.message;
}

TEST(ServiceConfig, RingCapacityMustBeAPowerOfTwo) {
  const std::string text = "[[source]]\nplugin = \"test_source\"\ndevice = \"d\"\n"
                           "ring_capacity = 1000\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "ring_capacity"));
  EXPECT_EQ(i.where, "[source.0]");
  EXPECT_EQ(i.key, "ring_capacity");
  EXPECT_NE(i.message.find("power of two"), std::string::npos) << i.message;
  EXPECT_NE(i.message.find("512 or 1024"), std::string::npos) << i.message;
}

TEST(ServiceConfig, SinkRingCapacityMustBeAPowerOfTwo) {
  const std::string text = kMinimal + "[[sink]]\nplugin = \"test_sink\"\nring_capacity = 3000\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "ring_capacity"));
  EXPECT_EQ(i.where, "[sink.0]");
}

TEST(ServiceConfig, AtLeastOneSourceIsRequired) {
  const Issue i = only_issue("[runtime]\nrate_hz = 100\n");
  EXPECT_EQ(i.key, "source");
  EXPECT_NE(i.message.find("at least one [[source]]"), std::string::npos) << i.message;
}

TEST(ServiceConfig, SourceWrittenAsASingleTableSaysToUseDoubleBrackets) {
  const std::string text = "[source]\nplugin = \"test_source\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, 1);
  EXPECT_NE(i.message.find("write [[source]]"), std::string::npos) << i.message;
}

TEST(ServiceConfig, UnknownSectionSuggestsWhereTheKeyBelongs) {
  const std::string text = "rate_hz = 100\n" + kMinimal + "[sinks]\n";
  const LoadResult r = parse(text);
  ASSERT_EQ(r.issues.size(), 2u) << all(r.issues);
  EXPECT_EQ(r.issues[0].line, 1);
  EXPECT_NE(r.issues[0].message.find("belongs in [runtime]"), std::string::npos);
  EXPECT_EQ(r.issues[1].line, line_of(text, "[sinks]"));
  EXPECT_NE(r.issues[1].message.find("did you mean \"sink\"?"), std::string::npos);
}

TEST(ServiceConfig, EstimatorSubTableIsValidatedAgainstThatPlugin) {
  const std::string text =
      kMinimal + "[estimator]\nprimary = \"test_estimator\"\n[estimator.test_estimator]\n"
                 "gain = 20\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "gain"));
  EXPECT_EQ(i.where, "[estimator.test_estimator]");
  EXPECT_EQ(i.key, "gain");
  EXPECT_NE(i.message.find("must be in [0, 10], got 20"), std::string::npos) << i.message;
}

TEST(ServiceConfig, OptionsForAnEstimatorThatIsNotChosenAreReported) {
  const std::string text =
      kMinimal + "[estimator]\nprimary = \"test_estimator\"\n[estimator.test_estimatr]\n"
                 "gain = 2\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "[estimator.test_estimatr]"));
  EXPECT_EQ(i.key, "test_estimatr");
  EXPECT_NE(i.message.find("did you mean \"test_estimator\"?"), std::string::npos) << i.message;
}

TEST(ServiceConfig, EstimatorNeedsAPrimaryOfTheEstimatorKind) {
  const std::string missing = kMinimal + "[estimator]\nfallback = \"test_fallback\"\n";
  const Issue a = only_issue(missing);
  EXPECT_EQ(a.key, "primary");
  EXPECT_EQ(a.line, line_of(missing, "[estimator]"));
  const std::string wrong = kMinimal + "[estimator]\nprimary = \"test_sink\"\n";
  const Issue b = only_issue(wrong);
  EXPECT_EQ(b.line, line_of(wrong, "primary"));
  EXPECT_NE(b.message.find("not a estimator plugin"), std::string::npos) << b.message;
}

TEST(ServiceConfig, EmptyPrimaryIsRefused) {
  const std::string text = kMinimal + "[estimator]\nprimary = \"\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "primary"));
  EXPECT_EQ(i.key, "primary");
}

TEST(ServiceConfig, SupervisorValueOutOfRange) {
  const std::string text = kMinimal +
                           "[estimator]\nprimary = \"test_estimator\"\n"
                           "supervisor = { disagreement_deg = 500 }\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "disagreement_deg"));
  EXPECT_EQ(i.where, "[estimator.supervisor]");
}

TEST(ServiceConfig, DuplicateNamesAreRefused) {
  const std::string text = "[[source]]\nplugin = \"test_source\"\ndevice = \"a\"\nname = \"imu\"\n"
                           "[[source]]\nplugin = \"test_source\"\ndevice = \"b\"\nname = \"imu\"\n";
  const Issue i = only_issue(text);
  EXPECT_EQ(i.line, line_of(text, "device = \"b\"") + 1);
  EXPECT_EQ(i.key, "name");
  EXPECT_NE(i.message.find("unique"), std::string::npos) << i.message;
}

TEST(ServiceConfig, DefaultNamesAreNumberedToStayUnique) {
  const LoadResult r = parse(kMinimal + kMinimal + kMinimal);
  ASSERT_TRUE(r.config.has_value()) << all(r.issues);
  ASSERT_EQ(r.config->sources.size(), 3u);
  EXPECT_EQ(r.config->sources[0].name, "test_source");
  EXPECT_EQ(r.config->sources[1].name, "test_source.2");
  EXPECT_EQ(r.config->sources[2].name, "test_source.3");
}

TEST(ServiceConfig, MoreSourcesThanDiagnosticsCanShowAreRefused) {
  std::string text;
  for (int i = 0; i <= insd::kMaxStreams; ++i) text += kMinimal;
  const Issue i = only_issue(text);
  EXPECT_EQ(i.key, "source");
  EXPECT_NE(i.message.find("at most " + std::to_string(insd::kMaxStreams)), std::string::npos)
      << i.message;
}

TEST(ServiceConfig, AllIssuesAreReportedInFileOrder) {
  const std::string text = "[runtime]\npriority = 100\n[[source]]\nplugin = \"test_source\"\n"
                           "device = \"d\"\nrate_hz = 0\n[[sink]]\nplugin = \"nope\"\n";
  const LoadResult r = parse(text);
  ASSERT_EQ(r.issues.size(), 3u) << all(r.issues);
  EXPECT_EQ(r.issues[0].key, "priority");
  EXPECT_EQ(r.issues[1].key, "rate_hz");
  EXPECT_EQ(r.issues[2].key, "plugin");
  EXPECT_LT(r.issues[0].line, r.issues[1].line);
  EXPECT_LT(r.issues[1].line, r.issues[2].line);
}

TEST(ServiceConfig, RelativePluginPathIsResolvedFromTheConfigFilesFolder) {
  std::string pattern = (fs::temp_directory_path() / "insd-config-XXXXXX").string();
  ASSERT_NE(mkdtemp(pattern.data()), nullptr);
  const fs::path dir{pattern};
  fs::create_directories(dir / "etc" / "plugins");
  fs::copy_file(fs::path{kPluginDir} / "libinsd_test_source.so",
                dir / "etc" / "plugins" / "libinsd_test_source.so");
  const fs::path file = dir / "etc" / "insd.toml";
  std::ofstream{file} << "[runtime]\nplugin_path = [\"plugins\"]\n" << kMinimal;

  PluginLoader loader{std::vector<std::string>{}};  // nothing but the config's own path
  const LoadResult r = insd::config::load_service_config(file.string(), loader);
  EXPECT_TRUE(r.config.has_value()) << all(r.issues);
  const std::string resolved = (dir / "etc" / "plugins").string();
  if (r.config) {
    ASSERT_EQ(r.config->runtime.plugin_path.size(), 1u);
    EXPECT_EQ(r.config->runtime.plugin_path[0], resolved);
  }
  EXPECT_EQ(loader.search_path(), std::vector<std::string>{resolved});
  fs::remove_all(dir);
}

TEST(ServiceConfig, UnreadableFileIsAnIssueNamingIt) {
  PluginLoader loader{{kPluginDir}};
  const LoadResult r = insd::config::load_service_config("/nonexistent/insd.toml", loader);
  EXPECT_FALSE(r.config.has_value());
  ASSERT_EQ(r.issues.size(), 1u);
  EXPECT_EQ(r.issues[0].file, "/nonexistent/insd.toml");
  EXPECT_NE(r.issues[0].message.find("cannot read"), std::string::npos);
}
