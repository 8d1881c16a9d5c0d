#include "sonopath/perception_io/output_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "recording_fixture.hpp"
#include "sonopath/core/error.hpp"

using sonopath::InputError;
using sonopath::perception::writeOutputFile;
using sonopath::test::readText;
using sonopath::test::TempDir;
namespace fs = std::filesystem;

namespace {

std::string failure(const std::string& path, const std::string& text) {
  try {
    writeOutputFile(path, text, "test file");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OutputFile, ReplacesAFileWholeAndLeavesNoTemporary) {
  TempDir dir;
  const auto file = dir.path() / "out.json";
  writeOutputFile(file.string(), "first", "test file");
  writeOutputFile(file.string(), "second, longer", "test file");
  EXPECT_EQ(readText(file), "second, longer");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

// A full device fails only when the buffer is flushed: the close is checked. Nothing is renamed over a
// device.
TEST(OutputFile, AFullDiskIsAnError) {
  ASSERT_TRUE(fs::exists("/dev/full"));
  EXPECT_EQ(failure("/dev/full", std::string(1 << 16, 'x')), "/dev/full: cannot write test file");
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  EXPECT_EQ(failure("/dev/null", "fine"), "");
}

TEST(OutputFile, AMissingFolderOrADirectoryIsAnErrorAndWritesNothing) {
  TempDir dir;
  EXPECT_NE(failure((dir.path() / "no" / "out.json").string(), "x").find("cannot write test file"),
            std::string::npos);
  EXPECT_FALSE(fs::exists(dir.path() / "no"));
  EXPECT_EQ(failure(dir.path().string(), "x"),
            dir.path().string() + ": cannot write test file (it is a directory)");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
}

// A file another library writes (a picture, a cloud): the writer sees a temporary name that keeps the
// extension (such writers pick the format by it), and onto a device the bytes go through the checked writes,
// so a writer that ignores its own failures (PCL's) still gets a full disk reported.
TEST(OutputFile, AnotherWritersFileKeepsItsExtensionAndAFullDiskIsStillAnError) {
  TempDir dir;
  const auto file = dir.path() / "picture.png";
  std::string seen;
  writeOutputFile(file.string(), "picture", [&](const std::string& p) {
    seen = p;
    std::ofstream(p) << "png";
    return true;
  });
  EXPECT_EQ(fs::path(seen).extension(), ".png");
  EXPECT_NE(seen, file.string());
  EXPECT_EQ(readText(file), "png");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
  const auto careless = [](const std::string& p) {
    std::ofstream(p) << std::string(1 << 16, 'x');
    return true;  // never checks
  };
  try {
    writeOutputFile("/dev/full", "picture", careless);
    ADD_FAILURE() << "no error for a full disk";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/dev/full: cannot write picture");
  }
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  EXPECT_THROW(writeOutputFile(file.string(), "picture", [](const std::string&) { return false; }),
               InputError);
  EXPECT_EQ(readText(file), "png");  // a failed write leaves the old file as it was
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}
