// Writing a job's folder: staged beside the target, checked by the validator when asked, moved
// into place only when complete (and valid).
#include <cstdlib>
#include <filesystem>
#include <string>
#include <utility>

#include <fmt/format.h>

#include "zomefab/fabrication.hpp"
#include "zomefab/output_folder.hpp"
#include "zomefab/pipeline.hpp"

namespace zomefab {

Result<std::optional<ValidationReport>> write_folder(const std::filesystem::path& dir, bool replace,
                                                     std::vector<std::pair<std::string, std::string>> files, bool validate,
                                                     const std::function<void(std::string_view)>& stage) {
  return write_folder(dir, replace, std::move(files), validate, stage, {});
}

Result<std::optional<ValidationReport>> write_folder(const std::filesystem::path& dir, bool replace,
                                                     std::vector<std::pair<std::string, std::string>> files, bool validate,
                                                     const std::function<void(std::string_view)>& stage, const StagedStep& before_commit,
                                                     const ProgressFn& progress) {
  const auto say = [&](const std::string& s) {
    if (stage) stage(s);
  };
  say("writing " + dir.string());
  auto out = StagedOutput::begin(dir, replace);
  if (!out) return out.error();
  for (auto& [name, text] : files) {
    if (Status st = out->write(name, text); !st) return st.error();
    std::string().swap(text);
  }
  if (before_commit) {
    auto more = before_commit(out->staging());
    if (!more) return more.error();
    for (const auto& [name, text] : *more)
      if (Status st = out->write(name, text); !st) return st.error();
  }
  std::optional<ValidationReport> check;
  if (validate) {
    // The folder is checked as a whole before it appears: frame and pieces.
    say("validating");
    auto v = validate_folder(out->staging(), progress);
    if (!v) return v.error();
    if (!v->ok()) {
      std::string list;
      for (const auto& p : v->problems) list += "\n  " + p;
      // For a look at what failed (docs/design.md, Diagnostics): the staged folder copied to
      // ZOMEFAB_DEBUG_FAILED_FOLDER before it is removed.
      if (const char* keep = std::getenv("ZOMEFAB_DEBUG_FAILED_FOLDER")) {
        std::error_code ec;
        std::filesystem::copy(out->staging(), keep, std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing, ec);
      }
      return make_error(ErrorCode::kInternal,
                        fmt::format("the result failed its own validation ({} problems); nothing written:{}", v->problems.size(), list));
    }
    check = std::move(*v);
  }
  if (Status st = out->commit(); !st) return st.error();
  return check;
}

}  // namespace zomefab
