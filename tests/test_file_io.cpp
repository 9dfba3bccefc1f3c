// Atomic writes (file_io.hpp): a file or folder is either the old one or the complete new one,
// and nothing temporary is left beside it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "stereo/file_io.hpp"
#include "temp_folder.hpp"

namespace stereo {
namespace {

namespace fs = std::filesystem;
using testing::Contains;
using testing::TempFolder;

std::string Slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

void Touch(const fs::path& file, const std::string& text) { std::ofstream(file) << text; }

// A second write replaces the contents, byte for byte (NULs included), and leaves one file.
TEST(WriteFileAtomically, ReplacesContentsAndLeavesNoTemporaryFile) {
  const TempFolder temp;
  const fs::path file = temp / "data.bin";
  ASSERT_TRUE(WriteFileAtomically(file, "first version").has_value());
  const std::string second("second\0version\n", 15);
  ASSERT_TRUE(WriteFileAtomically(file, second).has_value());
  EXPECT_EQ(Slurp(file), second);
  EXPECT_EQ(temp.Listing(), "data.bin");
}

// A file in a folder that does not exist is refused with the file's name; nothing is created.
TEST(WriteFileAtomically, RefusesAMissingFolder) {
  const TempFolder temp;
  const Expected<void> written = WriteFileAtomically(temp / "no/such/folder.txt", "x");
  ASSERT_FALSE(written.has_value());
  EXPECT_TRUE(Contains(written.error().message, "folder.txt"));
  EXPECT_EQ(temp.Listing(), "");
}

// ReadTextFile gives back what was written, and names a missing file or a folder.
TEST(ReadTextFile, ReadsAFileAndNamesAMissingOne) {
  const TempFolder temp;
  Touch(temp / "a.txt", "hello\n");
  const Expected<std::string> text = ReadTextFile(temp / "a.txt");
  ASSERT_TRUE(text.has_value()) << text.error().message;
  EXPECT_EQ(*text, "hello\n");
  const Expected<std::string> missing = ReadTextFile(temp / "b.txt");
  ASSERT_FALSE(missing.has_value());
  EXPECT_TRUE(Contains(missing.error().message, "b.txt: no such file"));
  const Expected<std::string> folder = ReadTextFile(temp.path());
  ASSERT_FALSE(folder.has_value());
  EXPECT_TRUE(Contains(folder.error().message, "is a folder"));
}

// An uncommitted staging folder disappears with its contents when the object is destroyed.
TEST(StagingFolder, DestructorRemovesAnUncommittedFolder) {
  const TempFolder temp;
  {
    const StagingFolder staging(temp / "scene");
    ASSERT_TRUE(staging.ok()) << staging.error();
    EXPECT_EQ(staging.path().parent_path(), temp.path());
    fs::create_directories(staging.path() / "sub");
    Touch(staging.path() / "sub" / "file.txt", "x");
  }
  EXPECT_EQ(temp.Listing(), "");
}

// Commit renames the staging folder into place (creating missing parents) and leaves no sibling.
TEST(StagingFolder, CommitMovesTheFolderIntoPlace) {
  const TempFolder temp;
  const fs::path destination = temp / "out" / "run1" / "scene";
  {
    StagingFolder staging(destination);
    ASSERT_TRUE(staging.ok()) << staging.error();
    Touch(staging.path() / "scene.yaml", "new");
    ASSERT_TRUE(staging.Commit(false).has_value());
  }
  EXPECT_EQ(Slurp(destination / "scene.yaml"), "new");
  EXPECT_EQ(fs::status(destination).permissions() & fs::perms::others_read, fs::perms::others_read);
  EXPECT_EQ(TempFolder::Listing(destination.parent_path()), "scene");
}

// Without overwrite a non-empty folder or a file at the destination is refused and kept as is;
// an empty folder is replaced.
TEST(StagingFolder, CommitRefusesANonEmptyDestinationWithoutOverwrite) {
  const TempFolder temp;
  fs::create_directories(temp / "full");
  Touch(temp / "full" / "keep.txt", "old");
  Touch(temp / "file", "old file");
  fs::create_directories(temp / "empty");
  for (const char* name : {"full", "file"}) {
    SCOPED_TRACE(name);
    StagingFolder staging(temp / name);
    ASSERT_TRUE(staging.ok()) << staging.error();
    const Expected<void> committed = staging.Commit(false);
    ASSERT_FALSE(committed.has_value());
    EXPECT_TRUE(Contains(committed.error().message, name));
    EXPECT_TRUE(Contains(committed.error().message, "already exists"));
  }
  EXPECT_EQ(Slurp(temp / "full" / "keep.txt"), "old");
  EXPECT_EQ(Slurp(temp / "file"), "old file");
  {
    StagingFolder staging(temp / "empty");
    Touch(staging.path() / "new.txt", "new");
    ASSERT_TRUE(staging.Commit(false).has_value());
  }
  EXPECT_EQ(Slurp(temp / "empty" / "new.txt"), "new");
  EXPECT_EQ(temp.Listing(), "empty file full");
}

// With overwrite the old folder (or file) is replaced whole and no copy of it is left behind.
TEST(StagingFolder, CommitWithOverwriteReplacesTheDestination) {
  const TempFolder temp;
  fs::create_directories(temp / "scene");
  Touch(temp / "scene" / "old.txt", "old");
  Touch(temp / "plain", "old file");
  for (const char* name : {"scene", "plain"}) {
    SCOPED_TRACE(name);
    StagingFolder staging(temp / name);
    Touch(staging.path() / "new.txt", "new");
    const Expected<void> committed = staging.Commit(true);
    ASSERT_TRUE(committed.has_value()) << committed.error().message;
    EXPECT_EQ(TempFolder::Listing(temp / name), "new.txt");
  }
  EXPECT_EQ(temp.Listing(), "plain scene");
}

}  // namespace
}  // namespace stereo
