// Atomic file and folder writes: nothing half-written is ever left where a user looks.
//
// A file is written to a temporary name in the same folder and renamed over its destination
// (rename is atomic within a file system); a folder is built under a temporary sibling name and
// renamed into place.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "stereo/expected.hpp"

namespace stereo {

// Reads a whole file; the message names the file when it is missing or unreadable.
Expected<std::string> ReadTextFile(const std::filesystem::path& file);

// Writes `contents` to FILE through a temporary file and a rename.
Expected<void> WriteFileAtomically(const std::filesystem::path& file, std::string_view contents);

// A temporary sibling folder that becomes `destination` on Commit(), and is removed otherwise.
class StagingFolder {
 public:
  // Creates DESTINATION's sibling ".DESTNAME.tmp-XXXXXX". Check ok() / error() after.
  explicit StagingFolder(std::filesystem::path destination);
  ~StagingFolder();
  StagingFolder(const StagingFolder&) = delete;
  StagingFolder& operator=(const StagingFolder&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  const std::filesystem::path& path() const { return staging_; }

  // Renames the staging folder to the destination. With `overwrite`, an existing destination is
  // first moved aside and removed only after the new folder is in place.
  Expected<void> Commit(bool overwrite);

 private:
  std::filesystem::path destination_;
  std::filesystem::path staging_;
  std::string error_;
  bool committed_ = false;
};

}  // namespace stereo
