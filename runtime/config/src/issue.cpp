#include "insd/config/issue.hpp"

#include <algorithm>

namespace insd::config {

std::string Issue::format() const {
  std::string out = file.empty() ? std::string{"<config>"} : file;
  if (line > 0) {
    out += ":" + std::to_string(line);
    if (column > 0) out += ":" + std::to_string(column);
  }
  out += ": ";
  if (!where.empty()) out += where + " ";
  if (!key.empty()) out += key + ": ";
  out += message;
  return out;
}

std::string format_issues(const std::vector<Issue>& issues) {
  std::vector<const Issue*> sorted;
  for (const Issue& i : issues) sorted.push_back(&i);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Issue* a, const Issue* b) {
    return a->line != b->line ? a->line < b->line : a->column < b->column;
  });
  std::string out;
  for (const Issue* i : sorted) out += i->format() + "\n";
  return out;
}

}  // namespace insd::config
