// Keys renamed so that "seed" names only the paper: a config that still uses an old key is
// refused by validation (insd --check-config exits 3), the message naming the new key.
#include <gtest/gtest.h>

#include <string>

#include "insd/config/service_config.hpp"
#include "insd/loader/plugin_loader.hpp"

namespace {

std::string issues_of(const std::string& toml) {
  insd::loader::PluginLoader loader;
  const insd::config::LoadResult r = insd::config::parse_service_config(toml, "renamed.toml", loader);
  EXPECT_FALSE(r.config.has_value());
  return insd::config::format_issues(r.issues);
}

TEST(RenamedKeys, SimSeedIsRefusedNamingRandomSeed) {
  const std::string text = issues_of("[[source]]\nplugin = \"sim\"\nseed = 3\n[estimator]\nprimary = \"ekf\"\n");
  EXPECT_NE(text.find("seed"), std::string::npos) << text;
  EXPECT_NE(text.find("random_seed"), std::string::npos) << text;
}

TEST(RenamedKeys, SeededBiasSigmasAreRefusedNamingTheWarmOnes) {
  const std::string text = issues_of(
      "[[source]]\nplugin = \"sim\"\n[estimator]\nprimary = \"ekf\"\n[estimator.ekf.ins]\n"
      "gyro_bias_seeded_rad_s = 0.01\naccel_bias_seeded_m_s2 = 0.1\n");
  EXPECT_NE(text.find("renamed gyro_bias_warm_rad_s"), std::string::npos) << text;
  EXPECT_NE(text.find("renamed accel_bias_warm_m_s2"), std::string::npos) << text;
}

TEST(RenamedKeys, TheNewKeysAreAccepted) {
  insd::loader::PluginLoader loader;
  const insd::config::LoadResult r = insd::config::parse_service_config(
      "[[source]]\nplugin = \"sim\"\nrandom_seed = 3\n[estimator]\nprimary = \"ekf\"\n[estimator.ekf.ins]\n"
      "gyro_bias_warm_rad_s = 0.01\naccel_bias_warm_m_s2 = 0.1\n",
      "renamed.toml", loader);
  EXPECT_TRUE(r.config.has_value()) << insd::config::format_issues(r.issues);
}

}  // namespace
