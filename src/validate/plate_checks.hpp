// The validator's checks of the fabrication files (private to src/validate): plates.json and its
// 3MFs hold every piece of pieces.json exactly once, each the piece's own solid, on the bed and
// clear of the others; estimates.json, when present, has its figures.
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace zomefab {

// Problems go to `problems`, notes to `warnings` (a folder built before plates were written has
// none: a warning, not a fault). `stl_volumes`: the pieces' STL volumes the caller measured
// already, by file as pieces.json names it (the pieces' check reads every STL; a file not in it
// is read here). Plates are read side by side; the problems come in plate order all the same.
void check_plates(const std::filesystem::path& dir, const std::map<std::string, double>& stl_volumes, std::vector<std::string>& problems,
                  std::vector<std::string>& warnings);

}  // namespace zomefab
