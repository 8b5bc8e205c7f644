// The report a person looks at: report.html in the output folder, opening offline in a browser
// (three.js from Debian's libjs-three copied beside it), with an interactive 3D view of the model,
// the frame and the pieces (an exploded-view slider, the assembly order step by step), the
// savings table and chart, the parts list, a picture of every piece and the plates; and PNG
// pictures (frame, pieces assembled, exploded, each piece) under report/. src/report/.
#pragma once
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "zomefab/progress.hpp"
#include "zomefab/status.hpp"

namespace zomefab {

struct ReportOptions {
  std::size_t piece_triangles = 6000;    // each piece simplified to about this for the 3D view
  std::size_t model_triangles = 40000;   // the model, likewise
  int picture_px = 900;                  // frame, assembled and exploded pictures (width)
  int piece_picture_px = 240;            // each piece's picture
  std::filesystem::path three_js = "/usr/share/javascript/three";  // Debian's libjs-three
  ProgressFn progress;  // told the view meshes and pictures as they are made (worker threads)
};

// Reads a built folder (pieces.json, pieces/, assembly.json, frame.json, bom.json, model.stl,
// report.json; estimates.json and plates.json when there) and returns report.html and the files
// under report/. Without three.js the page still opens and says why it has no 3D view.
Result<std::vector<std::pair<std::string, std::string>>> report_files(const std::filesystem::path& dir, const ReportOptions& options = {});

}  // namespace zomefab
