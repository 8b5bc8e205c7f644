// Output folders that are complete or absent, and reading a text file whole.
// src/io/output_folder.cpp.
#pragma once
#include <filesystem>
#include <string>

#include "zomefab/status.hpp"

namespace zomefab {

// An output folder that is complete or not written: files go into a hidden staging folder
// beside the target, and commit() moves it into place (replacing an existing folder only
// when `replace` is set). If commit() is never called the staging folder is removed.
class StagedOutput {
 public:
  static Result<StagedOutput> begin(const std::filesystem::path& target, bool replace);
  StagedOutput(StagedOutput&&) noexcept;
  StagedOutput& operator=(StagedOutput&&) noexcept;
  ~StagedOutput();
  Status write(const std::string& relative_name, const std::string& contents);
  Status commit();
  const std::filesystem::path& staging() const { return staging_; }

 private:
  StagedOutput(std::filesystem::path target, std::filesystem::path staging, bool replace);
  std::filesystem::path target_, staging_;
  bool replace_ = false;
  bool committed_ = false;
};

Result<std::string> read_text_file(const std::filesystem::path& path);

}  // namespace zomefab
