// The validator's checks of the fabrication files (private to src/validate): plates.json and its
// 3MFs hold every piece of pieces.json exactly once, each the piece's own solid, on the bed and
// clear of the others; estimates.json, when present, has its figures.
#pragma once
#include <filesystem>
#include <string>
#include <vector>

namespace zomefab {

// Problems go to `problems`, notes to `warnings` (a folder built before plates were written has
// none: a warning, not a fault).
void check_plates(const std::filesystem::path& dir, std::vector<std::string>& problems, std::vector<std::string>& warnings);

}  // namespace zomefab
