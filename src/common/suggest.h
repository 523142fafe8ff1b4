// "Did you mean ...?" for misspelt names: the closest candidate by edit distance.
#pragma once
#include <string>
#include <vector>

namespace phrisim {

// Edit distance: insertions, deletions, substitutions and swaps of neighbours, each 1.
size_t edit_distance(const std::string& a, const std::string& b);

// The candidate closest to `word` when it is close enough to be a typo (at most a third of the
// word's length away, and at least 1 edit allowed), else "".
std::string closest_name(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace phrisim
