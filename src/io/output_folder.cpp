// An output folder that is complete or absent: files are written into a hidden staging folder
// beside the target, flushed to disk, and commit() renames it into place. SIGINT, SIGTERM and
// SIGHUP on the way remove the staging folder (and put a replaced folder back) before the
// process ends as the signal would have ended it.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>

#include <array>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

#include "zomefab/output_folder.hpp"

namespace zomefab {

namespace fs = std::filesystem;

namespace {

Error io_error(const std::string& message) { return make_error(ErrorCode::kIo, message); }

std::string pid_text() { return std::to_string(static_cast<long long>(::getpid())); }

fs::path sibling(const fs::path& target, const std::string& suffix) {
  return target.parent_path() / ("." + target.filename().string() + suffix);
}

// What a signal handler must undo, kept where it can read it without allocating or locking: the
// paths (copied into the heap before they are published) of the staging folder's files and
// folders in the order made, and, while commit() has the old folder moved aside, the two names
// to move it back. One staged output at a time (the CLI writes one folder per run).
constexpr std::size_t kMaxEntries = 1 << 14;
struct Undo {
  std::array<const char*, kMaxEntries> made{};  // files and folders, in the order made
  std::array<char, kMaxEntries> is_dir{};
  std::atomic<std::size_t> count{0};
  std::atomic<const char*> old_aside{nullptr}, target{nullptr};
  std::atomic<bool> active{false};
};
Undo g_undo;

const char* keep(const fs::path& p) { return ::strdup(p.c_str()); }  // freed when the next folder begins
void record(const fs::path& p, bool dir) {
  const std::size_t k = g_undo.count.load();
  if (k >= kMaxEntries) return;  // then the signal leaves the rest; the next run clears its folder
  g_undo.made[k] = keep(p);
  g_undo.is_dir[k] = dir;
  g_undo.count.store(k + 1);
}

extern "C" void undo_on_signal(int sig) {
  if (g_undo.active.load()) {
    for (std::size_t k = g_undo.count.load(); k-- > 0;) {  // unlink and rmdir are async-signal-safe
      if (g_undo.is_dir[k])
        ::rmdir(g_undo.made[k]);
      else
        ::unlink(g_undo.made[k]);
    }
    const char* old = g_undo.old_aside.load();
    const char* target = g_undo.target.load();
    if (old && target) ::rename(old, target);  // --force: the old folder back in place
  }
  ::signal(sig, SIG_DFL);
  ::raise(sig);
}

void install_handlers() {
  static const bool installed = [] {
    for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
      struct sigaction sa {};
      sa.sa_handler = undo_on_signal;
      sigemptyset(&sa.sa_mask);
      struct sigaction before {};
      ::sigaction(sig, nullptr, &before);
      if (before.sa_handler == SIG_IGN) continue;  // e.g. nohup: keep ignoring
      ::sigaction(sig, &sa, nullptr);
    }
    return true;
  }();
  (void)installed;
}

// Data and name on disk before the rename makes them visible.
bool flush_to_disk(const fs::path& p, bool dir) {
  const int fd = ::open(p.c_str(), dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) return false;
  const bool ok = ::fsync(fd) == 0;
  ::close(fd);
  return ok;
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
    g_undo.active.store(false);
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
  install_handlers();
  g_undo.active.store(false);
  // The previous folder's copies (the handler reads them only while active): freed, so that a
  // process writing many folders (the tests) does not leak them (LeakSanitizer found 9).
  for (std::size_t k = g_undo.count.load(); k-- > 0;) ::free(const_cast<char*>(g_undo.made[k]));
  g_undo.count.store(0);
  ::free(const_cast<char*>(g_undo.old_aside.exchange(nullptr)));
  ::free(const_cast<char*>(g_undo.target.exchange(nullptr)));
  record(staging, true);
  if (!fs::create_directory(staging, ec) || ec)
    return io_error("cannot create staging folder " + staging.string() + ": " +
                    (ec ? ec.message() : std::string("already exists")));
  g_undo.target.store(keep(target));
  g_undo.active.store(true);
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
    // Each folder recorded before it is made (a signal between the two only fails an rmdir).
    fs::path dir = staging_;
    for (const fs::path& part : rel.parent_path()) {
      dir /= part;
      if (fs::exists(dir, ec)) continue;
      record(dir, true);
      fs::create_directory(dir, ec);
      if (ec) return io_error("cannot create folder " + dir.string() + ": " + ec.message());
    }
  }
  record(file, false);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  if (!out) return io_error("cannot open " + file.string() + " for writing");
  out.write(contents.data(), static_cast<std::streamsize>(contents.size()));
  out.close();
  if (!out) return io_error("cannot write " + file.string() + " (disk full?)");
  if (!flush_to_disk(file, false)) return io_error("cannot flush " + file.string() + " to disk");
  return {};
}

Status StagedOutput::commit() {
  if (committed_ || staging_.empty()) return io_error("output folder " + target_.string() + " is already committed");
  std::error_code ec;
  // Every folder's names on disk too (the files were flushed as written).
  for (std::size_t k = g_undo.count.load(); k-- > 0;)
    if (g_undo.is_dir[k]) flush_to_disk(g_undo.made[k], true);
  fs::path old;
  if (fs::exists(fs::symlink_status(target_, ec))) {
    if (!replace_) return io_error("output folder " + target_.string() + " exists; use --force to replace it");
    old = sibling(target_, ".old-" + pid_text());
    fs::remove_all(old, ec);
    // A signal from here until the new folder is in place moves the old one back.
    // (Published before the rename: moving back a folder not yet moved fails harmlessly.)
    g_undo.old_aside.store(keep(old));
    fs::rename(target_, old, ec);
    if (ec) {
      ::free(const_cast<char*>(g_undo.old_aside.exchange(nullptr)));
      return io_error("cannot move the old " + target_.string() + " aside: " + ec.message());
    }
  }
  // A signal during this rename: before it, the staging folder goes and the old one comes back;
  // after it, the unlinks find nothing and the old folder cannot move onto the new one (it stays
  // beside it as .old-PID): the new folder is complete either way.
  fs::rename(staging_, target_, ec);
  g_undo.active.store(false);
  ::free(const_cast<char*>(g_undo.old_aside.exchange(nullptr)));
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
