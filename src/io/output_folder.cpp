// An output folder that is complete or absent: files are written into a hidden staging folder
// beside the target, and commit() renames it into place.
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "zomefab/io.hpp"

namespace zomefab {

namespace fs = std::filesystem;

namespace {

Error io_error(const std::string& message) { return make_error(ErrorCode::kIo, message); }

std::string pid_text() { return std::to_string(static_cast<long long>(::getpid())); }

fs::path sibling(const fs::path& target, const std::string& suffix) {
  return target.parent_path() / ("." + target.filename().string() + suffix);
}

}  // namespace

StagedOutput::StagedOutput(fs::path target, fs::path staging, bool replace)
    : target_(std::move(target)), staging_(std::move(staging)), replace_(replace) {}

StagedOutput::StagedOutput(StagedOutput&& other) noexcept
    : target_(std::move(other.target_)),
      staging_(std::move(other.staging_)),
      replace_(other.replace_),
      committed_(other.committed_) {
  other.staging_.clear();
  other.committed_ = true;  // the moved-from object owns nothing
}

StagedOutput& StagedOutput::operator=(StagedOutput&& other) noexcept {
  if (this != &other) {
    if (!committed_ && !staging_.empty()) {
      std::error_code ec;
      fs::remove_all(staging_, ec);
    }
    target_ = std::move(other.target_);
    staging_ = std::move(other.staging_);
    replace_ = other.replace_;
    committed_ = other.committed_;
    other.staging_.clear();
    other.committed_ = true;
  }
  return *this;
}

StagedOutput::~StagedOutput() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

Result<StagedOutput> StagedOutput::begin(const fs::path& target_in, bool replace) {
  fs::path target = target_in.lexically_normal();
  if (!target.empty() && target.filename().empty()) target = target.parent_path();  // "out/" -> "out"
  const std::string name = target.filename().string();
  if (target.empty() || name.empty() || name == "." || name == "..")
    return io_error("output folder \"" + target_in.string() + "\" is not a usable folder name");
  if (target.parent_path().empty()) target = fs::path(".") / target;

  std::error_code ec;
  const fs::file_status st = fs::symlink_status(target, ec);
  if (fs::exists(st)) {
    if (!replace) return io_error("output folder " + target.string() + " exists; use --force to replace it");
    if (!fs::is_directory(fs::status(target, ec)))
      return io_error("output path " + target.string() + " exists and is not a folder; not replacing it");
  }
  const fs::path parent = target.parent_path();
  if (!fs::exists(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) return io_error("cannot create folder " + parent.string() + ": " + ec.message());
  } else if (!fs::is_directory(parent, ec)) {
    return io_error("cannot write into " + parent.string() + ": it is not a folder");
  }
  const fs::path staging = sibling(target, ".partial-" + pid_text());
  fs::remove_all(staging, ec);
  if (ec) return io_error("cannot clear staging folder " + staging.string() + ": " + ec.message());
  if (!fs::create_directory(staging, ec) || ec)
    return io_error("cannot create staging folder " + staging.string() + ": " +
                    (ec ? ec.message() : std::string("already exists")));
  return StagedOutput(target, staging, replace);
}

Status StagedOutput::write(const std::string& relative_name, const std::string& contents) {
  if (committed_ || staging_.empty()) return io_error("cannot write " + relative_name + ": the output is already committed");
  const fs::path rel = fs::path(relative_name).lexically_normal();
  if (rel.empty() || rel.is_absolute() || rel.has_root_name() || *rel.begin() == ".." || rel.filename().empty())
    return io_error("output file name \"" + relative_name + "\" must be a relative path inside the output folder");
  const fs::path file = staging_ / rel;
  std::error_code ec;
  if (rel.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) return io_error("cannot create folder " + file.parent_path().string() + ": " + ec.message());
  }
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return io_error("cannot open " + file.string() + " for writing");
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) return io_error("cannot write " + file.string() + " (disk full?)");
  return {};
}

Status StagedOutput::commit() {
  if (committed_ || staging_.empty()) return io_error("output folder " + target_.string() + " is already committed");
  std::error_code ec;
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    if (!replace_) return io_error("output folder " + target_.string() + " exists; use --force to replace it");
    old = sibling(target_, ".old-" + pid_text());
    fs::remove_all(old, ec);
    fs::rename(target_, old, ec);
    if (ec) return io_error("cannot move the old " + target_.string() + " aside: " + ec.message());
  }
  fs::rename(staging_, target_, ec);
  if (ec) {
    const std::string why = ec.message();
    if (!old.empty()) {
      std::error_code ec2;
      fs::rename(old, target_, ec2);  // put the old folder back
    }
    return io_error("cannot move " + staging_.string() + " to " + target_.string() + ": " + why);
  }
  committed_ = true;
  if (!old.empty()) fs::remove_all(old, ec);  // best effort: the new folder is in place
  return {};
}

Result<std::string> read_text_file(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return io_error("cannot read " + path.string() + ": no such file");
  if (fs::is_directory(path, ec)) return io_error("cannot read " + path.string() + ": it is a folder");
  std::ifstream in(path, std::ios::binary);
  if (!in) return io_error("cannot open " + path.string() + " for reading");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) return io_error("error while reading " + path.string());
  return ss.str();
}

}  // namespace zomefab
