// The project's file formats, one header each (every format is documented in docs/outputs.md):
// writers return text or bytes (pure functions); the output folder is written through
// StagedOutput so that it is complete or absent. Include the one you need; this header is the
// index and includes them all.
#pragma once
#include "zomefab/bom.hpp"
#include "zomefab/frame_json.hpp"
#include "zomefab/output_folder.hpp"
#include "zomefab/preview.hpp"
#include "zomefab/stl.hpp"
#include "zomefab/zome_files.hpp"
