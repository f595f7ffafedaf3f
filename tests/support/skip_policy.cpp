#include "skip_policy.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace insd::test {
namespace {

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r") - first + 1);
}

// The message of the case's first skip (GTEST_SKIP() << "..."), "" when it gave none.
std::string skip_message(const ::testing::TestResult& result) {
  for (int i = 0; i < result.total_part_count(); ++i) {
    const ::testing::TestPartResult& part = result.GetTestPartResult(i);
    if (part.skipped()) return part.message();
  }
  return {};
}

}  // namespace

std::vector<AllowedSkip> parse_skip_allowlist(const std::string& text, std::vector<std::string>& errors) {
  std::vector<AllowedSkip> out;
  std::istringstream lines(text);
  int number = 0;
  for (std::string line; std::getline(lines, line);) {
    ++number;
    line = trim(line);
    if (line.empty() || line.front() == '#') continue;
    const auto bar1 = line.find('|');
    const auto bar2 = bar1 == std::string::npos ? std::string::npos : line.find('|', bar1 + 1);
    AllowedSkip e;
    if (bar2 != std::string::npos) {
      e = {trim(line.substr(0, bar1)), trim(line.substr(bar1 + 1, bar2 - bar1 - 1)), trim(line.substr(bar2 + 1))};
    }
    if (e.test.empty() || e.message_prefix.empty() || e.reason.empty()) {
      errors.push_back("line " + std::to_string(number) +
                       ": expected 'Suite.Name | skip message prefix | reason', each part non-empty");
      continue;
    }
    out.push_back(std::move(e));
  }
  return out;
}

const AllowedSkip* find_allowed_skip(const std::vector<AllowedSkip>& allowed, const std::string& test,
                                     const std::string& message) {
  for (const AllowedSkip& e : allowed) {
    if (e.test == test && message.compare(0, e.message_prefix.size(), e.message_prefix) == 0) return &e;
  }
  return nullptr;
}

bool running_under_ci() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && *ci != '\0';
}

SkipPolicy::SkipPolicy(bool ci, std::string allowlist_path) : ci_(ci), path_(std::move(allowlist_path)) {
  std::ifstream in(path_);
  if (!in) {
    errors_.push_back("cannot read it");
    return;
  }
  std::stringstream text;
  text << in.rdbuf();
  allowed_ = parse_skip_allowlist(text.str(), errors_);
}

void SkipPolicy::OnTestEnd(const ::testing::TestInfo& info) {
  if (!info.result()->Skipped()) return;
  const std::string test = std::string(info.test_suite_name()) + "." + info.name();
  const std::string message = skip_message(*info.result());
  const AllowedSkip* allowed = find_allowed_skip(allowed_, test, message);
  std::printf("insd-test: SKIPPED %s: %s%s%s\n", test.c_str(), message.empty() ? "(no reason given)" : message.c_str(),
              allowed != nullptr ? " (allow-listed: " : "", allowed != nullptr ? (allowed->reason + ")").c_str() : "");
  std::fflush(stdout);
  if (!ci_ || allowed != nullptr) return;
  std::string why = test + " skipped under CI (\"" + message + "\"): a skip fails CI unless " + path_ +
                    " names the case, its skip message and why it cannot run in every CI environment; "
                    "otherwise install what it needs (deploy/install-deps.sh test) so it runs";
  for (const std::string& e : errors_) why += "\n  " + path_ + ": " + e;
  ADD_FAILURE() << why;
}

void SkipPolicy::OnTestProgramEnd(const ::testing::UnitTest& unit) {
  if (unit.skipped_test_count() > 0 && unit.successful_test_count() == 0 && unit.failed_test_count() == 0) {
    std::printf("%s\n", INSD_EVERY_SKIPPED_LINE);
    std::fflush(stdout);
  }
}

}  // namespace insd::test
