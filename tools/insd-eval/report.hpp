// Printing an evaluation: a table for people, JSON for scripts (NaN -> null).
#pragma once

#include <ostream>
#include <string>

#include "insd/asl/dataset_info.hpp"
#include "insd/eval/evaluate.hpp"
#include "insd/eval/gnss_scores.hpp"

namespace insd::eval_tool {

struct GnssReport {
  std::string from;  // "recording", "data set", or "" (no fixes to score: nothing printed)
  eval::GnssScores scores;
};

void print_text(std::ostream& out, const asl::DatasetInfo& info, const eval::Evaluation& ev,
                const GnssReport& gnss, std::int64_t time_offset_ns);
void print_json(std::ostream& out, const asl::DatasetInfo& info, const eval::Evaluation& ev,
                const GnssReport& gnss, std::int64_t time_offset_ns);
std::string json_escape(const std::string& s);
// The local position's line (nothing without one); print_text includes it.
void print_local(std::ostream& out, const eval::DisplacementScores& d);

}  // namespace insd::eval_tool
