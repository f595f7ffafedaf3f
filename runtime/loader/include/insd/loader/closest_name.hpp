// "Did you mean ...?" for misspelt keys and plugin names: the candidate with the smallest edit
// distance, if it is close enough to be a plausible typo rather than a different word.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace insd::loader {

// Levenshtein distance (insert, delete, substitute; each costs 1), case-sensitive.
std::size_t edit_distance(std::string_view a, std::string_view b);

// The closest candidate within max(2, |word| / 3) edits, or nothing.
std::optional<std::string> closest_name(std::string_view word,
                                        std::span<const std::string> candidates);

}  // namespace insd::loader
