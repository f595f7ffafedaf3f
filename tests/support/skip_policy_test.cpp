// The skip policy of every insd test binary (skip_policy.hpp): the allow-list format, and a probe
// binary run as ctest runs it, with and without CI, where a skip must be seen per case and must
// fail under CI unless allow-listed for that message.
#include "skip_policy.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>

#include "run_process.hpp"

using insd::test::find_allowed_skip;
using insd::test::parse_skip_allowlist;
using insd::test::run_process;

namespace {

// The probe with only `filter`'s cases; CI set to `ci` (unset when nullopt).
insd::test::ProcessResult run_probe(const std::string& filter, std::optional<std::string> ci) {
  const char* before = std::getenv("CI");
  const std::optional<std::string> saved = before ? std::optional<std::string>(before) : std::nullopt;
  if (ci) setenv("CI", ci->c_str(), 1);
  else unsetenv("CI");
  auto r = run_process({SKIP_PROBE, "--gtest_filter=" + filter});
  if (saved) setenv("CI", saved->c_str(), 1);
  else unsetenv("CI");
  return r;
}

bool has(const std::string& out, const std::string& text) { return out.find(text) != std::string::npos; }

}  // namespace

TEST(SkipAllowlist, ParsesCaseMessageAndReasonAndReportsMalformedLines) {
  std::vector<std::string> errors;
  const auto entries = parse_skip_allowlist(
      "# comment\n\nA.B | needs root | CI may be unprivileged\nC.D | only two parts\nE.F | | no message\n", errors);
  ASSERT_EQ(entries.size(), 1u);
  EXPECT_EQ(entries[0].test, "A.B");
  EXPECT_EQ(entries[0].message_prefix, "needs root");
  EXPECT_EQ(entries[0].reason, "CI may be unprivileged");
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_TRUE(has(errors[0], "line 4")) << errors[0];
  EXPECT_TRUE(has(errors[1], "line 5")) << errors[1];
}

TEST(SkipAllowlist, AllowsOnlyTheNamedCaseWithItsMessage) {
  std::vector<std::string> errors;
  const auto entries = parse_skip_allowlist("A.B | needs root | why\n", errors);
  EXPECT_NE(find_allowed_skip(entries, "A.B", "needs root to chown"), nullptr);
  EXPECT_EQ(find_allowed_skip(entries, "A.B", "no user 'nobody'"), nullptr);
  EXPECT_EQ(find_allowed_skip(entries, "A.C", "needs root to chown"), nullptr);
}

TEST(SkipAllowlist, TheTreesAllowListIsWellFormed) {
  std::ifstream in(INSD_SKIP_ALLOWLIST_FOR_TEST);
  ASSERT_TRUE(in) << INSD_SKIP_ALLOWLIST_FOR_TEST;
  std::stringstream text;
  text << in.rdbuf();
  std::vector<std::string> errors;
  EXPECT_FALSE(parse_skip_allowlist(text.str(), errors).empty());
  for (const auto& e : errors) ADD_FAILURE() << INSD_SKIP_ALLOWLIST_FOR_TEST << ": " << e;
}

TEST(SkipPolicy, OutsideCiASkipPassesButIsPrintedByNameAndMarksAnAllSkippedBinary) {
  const auto r = run_probe("Probe.UnlistedSkip", std::nullopt);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "insd-test: SKIPPED Probe.UnlistedSkip: prerequisite missing")) << r.output;
  EXPECT_TRUE(has(r.output, EVERY_SKIPPED_LINE)) << r.output;
  // An empty CI is no CI, as in the Makefile.
  EXPECT_EQ(run_probe("Probe.UnlistedSkip", "").exit_code, 0);
}

TEST(SkipPolicy, UnderCiASkipNotOnTheAllowListFailsItsCaseNamingTheAllowList) {
  const auto r = run_probe("Probe.UnlistedSkip", "true");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_TRUE(has(r.output, "[  FAILED  ] Probe.UnlistedSkip")) << r.output;
  EXPECT_TRUE(has(r.output, "Probe.UnlistedSkip skipped under CI")) << r.output;
  EXPECT_TRUE(has(r.output, PROBE_ALLOWLIST)) << r.output;
  EXPECT_FALSE(has(r.output, EVERY_SKIPPED_LINE)) << r.output;
}

TEST(SkipPolicy, UnderCiAnAllowListedCaseSkipsOnlyWithItsListedMessage) {
  const auto allowed = run_probe("Probe.AllowListedSkip", "true");
  EXPECT_EQ(allowed.exit_code, 0) << allowed.output;
  EXPECT_TRUE(has(allowed.output, "(allow-listed: the probe's allowed skip)")) << allowed.output;
  EXPECT_TRUE(has(allowed.output, EVERY_SKIPPED_LINE)) << allowed.output;

  const auto other = run_probe("Probe.AllowListedCaseOtherMessage", "true");
  EXPECT_EQ(other.exit_code, 1) << other.output;
  EXPECT_TRUE(has(other.output, "[  FAILED  ] Probe.AllowListedCaseOtherMessage")) << other.output;
}

TEST(SkipPolicy, ABinaryWithPassesAndAnAllowedSkipPassesAndIsNotMarkedSkipped) {
  const auto r = run_probe("Probe.Passes:Probe.AllowListedSkip", "true");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r.output, "insd-test: SKIPPED Probe.AllowListedSkip")) << r.output;
  EXPECT_FALSE(has(r.output, EVERY_SKIPPED_LINE)) << r.output;
}
