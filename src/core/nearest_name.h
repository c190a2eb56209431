// "Did you mean" for error messages: the name a mistyped word was probably meant to be.
#pragma once

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

namespace brume::core {

// Levenshtein distance (insertions, deletions, substitutions of single characters).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The candidate nearest to `word` if it lies within edit distance 2 (the first of equals);
// none otherwise, and none for words over 64 characters (not a typo, and not worth the
// distance's quadratic cost).
std::optional<std::string_view> nearest_name(std::string_view word,
                                             std::span<const std::string_view> candidates);

}  // namespace brume::core
