// Error plots through gnuplot (pngcairo): error over time, and for navigation data the trajectory
// estimate vs truth. The data goes to a temporary file; gnuplot reads a script on its stdin.
#pragma once

#include <filesystem>
#include <string>

#include "insd/eval/evaluate.hpp"

namespace insd::eval_tool {

// Returns "" on success, else why the plot could not be made.
std::string plot_errors(const eval::Evaluation& ev, const std::string& title, const std::filesystem::path& png);

}  // namespace insd::eval_tool
