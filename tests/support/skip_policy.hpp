// What a skipped GoogleTest case means in insd's suite (issue 16): ctest sees only a binary's exit
// code, and GTEST_SKIP exits 0, so without this a suite whose prerequisites are missing "passes".
//
// Every skipped case is printed by name with its reason (a line ctest's log keeps, and
// SKIP_REGULAR_EXPRESSION matches when a binary's only outcome is skips). Under CI (the CI
// environment variable set and not empty, as CI services set CI=true and as the Makefile reads it)
// a skip fails its case unless the allow-list names the case, the skip message it may give and
// why it cannot run everywhere CI may run.
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace insd::test {

struct AllowedSkip {
  std::string test;            // "Suite.Name"
  std::string message_prefix;  // the skip message starts with this
  std::string reason;          // why the case cannot run in every CI environment
};

// Entries of an allow-list file: "Suite.Name | skip message prefix | reason" a line, '#' comments.
// A malformed line is returned in `errors` (with its line number) and gives no entry.
std::vector<AllowedSkip> parse_skip_allowlist(const std::string& text, std::vector<std::string>& errors);

// The entry that allows `test` to skip with `message`, or nullptr.
const AllowedSkip* find_allowed_skip(const std::vector<AllowedSkip>& allowed, const std::string& test,
                                     const std::string& message);

// Prints each skip; under CI adds a failure to a skipped case the allow-list does not name.
// Append it to the listeners: OnTestEnd runs in reverse order, so it runs before the printer,
// which then reports the case as FAILED.
class SkipPolicy final : public ::testing::EmptyTestEventListener {
 public:
  SkipPolicy(bool ci, std::string allowlist_path);
  void OnTestEnd(const ::testing::TestInfo& info) override;
  // Prints INSD_EVERY_SKIPPED_LINE (cmake/InsdHelpers.cmake) when every case that ran skipped.
  void OnTestProgramEnd(const ::testing::UnitTest& unit) override;

 private:
  bool ci_;
  std::string path_;
  std::vector<AllowedSkip> allowed_;
  std::vector<std::string> errors_;  // the allow-list's own problems, reported with a failing skip
};

// CI as the Makefile reads it: the variable set and not empty.
bool running_under_ci();

}  // namespace insd::test
