#pragma once
#include <string>
#include <vector>

namespace millsim::scene {

// The candidate closest to `word` in edit distance, or "" when none is close
// enough to be a plausible typo (distance above a third of the length, min 2).
std::string closest_match(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace millsim::scene
