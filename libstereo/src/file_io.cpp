// Atomic file and folder writes on POSIX: a temporary name in the same directory (so rename(2)
// never crosses a file system), fsync before the rename (so a crash cannot leave a renamed but
// empty file), and RENAME_EXCHANGE to replace a folder without a moment where it is missing.
#include "stereo/file_io.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <system_error>
#include <vector>

namespace stereo {
namespace fs = std::filesystem;
namespace {

std::string ErrnoText(int error) {
  return std::error_code(error, std::generic_category()).message();
}

// The folder a relative name like "scene.yaml" lives in: "." rather than "".
fs::path ParentOf(const fs::path& path) {
  const fs::path parent = path.parent_path();
  return parent.empty() ? fs::path(".") : parent;
}

// "a/b/" names the folder b: drop the trailing separator so filename() is "b".
fs::path WithoutTrailingSeparator(fs::path path) {
  if (!path.has_filename() && path.has_parent_path()) path = path.parent_path();
  return path;
}

// Makes a mkstemp/mkdtemp template "DIR/.NAME.SUFFIX-XXXXXX" as a mutable buffer.
std::vector<char> TempTemplate(const fs::path& target, const char* suffix) {
  const std::string pattern =
      (ParentOf(target) / ("." + target.filename().string() + "." + suffix + "-XXXXXX")).string();
  return std::vector<char>(pattern.begin(), pattern.end() + 1);  // with the terminating NUL
}

// Flushes a directory entry (a rename) to disk. Best effort: some file systems refuse fsync on
// a directory, and the rename has already happened either way.
void SyncDirectory(const fs::path& directory) {
  const int fd = ::open(directory.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

bool WriteAll(int fd, std::string_view contents) {
  while (!contents.empty()) {
    const ssize_t written = ::write(fd, contents.data(), contents.size());
    if (written < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    contents.remove_prefix(static_cast<std::size_t>(written));
  }
  return true;
}

}  // namespace

Expected<std::string> ReadTextFile(const fs::path& file) {
  std::error_code error;
  const fs::file_status status = fs::status(file, error);
  if (error && error != std::errc::no_such_file_or_directory) {
    return Unexpected(file.string() + ": cannot be read: " + error.message());  // e.g. EACCES
  }
  if (!fs::exists(status)) return Unexpected(file.string() + ": no such file");
  if (fs::is_directory(status)) return Unexpected(file.string() + ": is a folder, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) return Unexpected(file.string() + ": cannot be opened: " + ErrnoText(errno));
  std::ostringstream contents;
  contents << in.rdbuf();
  if (in.bad()) return Unexpected(file.string() + ": cannot be read: " + ErrnoText(errno));
  return contents.str();
}

Expected<void> WriteFileAtomically(const fs::path& file, std::string_view contents) {
  std::vector<char> temp = TempTemplate(file, "tmp");
  const int fd = ::mkstemp(temp.data());
  if (fd < 0) {
    return Unexpected(file.string() +
                      ": cannot create a temporary file beside it: " + ErrnoText(errno));
  }
  // mkstemp creates the file 0600; a data file is meant to be readable like any other. (The
  // process umask cannot be read without changing it, which is not thread-safe.)
  ::fchmod(fd, 0644);
  int write_error = 0;
  if (!WriteAll(fd, contents) || ::fsync(fd) != 0) write_error = errno;
  if (::close(fd) != 0 && write_error == 0) write_error = errno;
  if (write_error != 0) {
    ::unlink(temp.data());
    return Unexpected(file.string() + ": cannot be written: " + ErrnoText(write_error));
  }
  if (std::rename(temp.data(), file.c_str()) != 0) {
    const int rename_error = errno;
    ::unlink(temp.data());
    return Unexpected(file.string() + ": cannot be replaced: " + ErrnoText(rename_error));
  }
  SyncDirectory(ParentOf(file));
  return {};
}

StagingFolder::StagingFolder(fs::path destination)
    : destination_(WithoutTrailingSeparator(std::move(destination))) {
  // Missing parents are created so that a tool can be pointed at "out/run1/scene_0001"; they
  // are plain folders and are left in place if the write later fails.
  std::error_code error;
  fs::create_directories(ParentOf(destination_), error);
  if (error) {
    error_ = destination_.string() + ": cannot create its parent folder: " + error.message();
    return;
  }
  std::vector<char> temp = TempTemplate(destination_, "tmp");
  if (::mkdtemp(temp.data()) == nullptr) {
    error_ =
        destination_.string() + ": cannot create a staging folder beside it: " + ErrnoText(errno);
    return;
  }
  staging_ = temp.data();
  // mkdtemp creates the folder 0700; once renamed into place it is an ordinary data folder.
  ::chmod(staging_.c_str(), 0755);
}

StagingFolder::~StagingFolder() {
  if (committed_ || staging_.empty()) return;
  std::error_code ignored;  // nothing useful can be done about a failure in a destructor
  fs::remove_all(staging_, ignored);
}

Expected<void> StagingFolder::Commit(bool overwrite) {
  HMI_CHECK(ok() && !committed_);
  // rename(2) replaces an empty folder and refuses a non-empty one (ENOTEMPTY or EEXIST) or a
  // file (ENOTDIR) in one atomic step, so no check-then-act race decides what gets replaced.
  if (std::rename(staging_.c_str(), destination_.c_str()) == 0) {
    committed_ = true;
    SyncDirectory(ParentOf(destination_));
    return {};
  }
  const int rename_error = errno;
  if (rename_error != ENOTEMPTY && rename_error != EEXIST && rename_error != ENOTDIR) {
    return Unexpected(destination_.string() +
                      ": cannot move the new folder into place: " + ErrnoText(rename_error));
  }
  if (!overwrite) {
    return Unexpected(
        destination_.string() +
        ": already exists and is not empty; refusing to replace it (not overwriting)");
  }

  // Swap the new folder and the old one atomically; the staging name then holds the old folder.
  if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, destination_.c_str(), RENAME_EXCHANGE) !=
      0) {
    if (errno != EINVAL && errno != ENOSYS) {
      return Unexpected(destination_.string() + ": cannot replace it: " + ErrnoText(errno));
    }
    // No RENAME_EXCHANGE on this file system: move the old one aside, then the new one in. The
    // destination is briefly missing, but never half-written.
    std::vector<char> aside = TempTemplate(destination_, "old");
    if (::mkdtemp(aside.data()) == nullptr) {
      return Unexpected(destination_.string() +
                        ": cannot make room to replace it: " + ErrnoText(errno));
    }
    const fs::path previous = fs::path(aside.data()) / "previous";
    if (std::rename(destination_.c_str(), previous.c_str()) != 0) {
      const int aside_error = errno;
      ::rmdir(aside.data());
      return Unexpected(destination_.string() +
                        ": cannot move it aside: " + ErrnoText(aside_error));
    }
    if (std::rename(staging_.c_str(), destination_.c_str()) != 0) {
      const int move_error = errno;
      std::rename(previous.c_str(), destination_.c_str());  // put the old folder back
      ::rmdir(aside.data());
      return Unexpected(destination_.string() +
                        ": cannot move the new folder into place: " + ErrnoText(move_error));
    }
    staging_ = aside.data();
  }
  committed_ = true;
  SyncDirectory(ParentOf(destination_));
  std::error_code ignored;  // the new folder is in place; a leftover old copy is only litter
  fs::remove_all(staging_, ignored);
  return {};
}

}  // namespace stereo
