#include "app/atomic_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>

#include "test_util.hpp"

namespace sslrl::app {
namespace {

TEST(AtomicFile, CommitPutsTheWholeFileInPlace) {
  testing::ScratchDir dir;
  const std::string target = dir.file("out.json");
  {
    AtomicFile f(target);
    f.stream() << "{\"a\": 1}\n";
    EXPECT_FALSE(std::filesystem::exists(target)) << "visible before commit";
    EXPECT_TRUE(std::filesystem::exists(f.temp_path()));
    EXPECT_EQ(f.temp_path().parent_path(), std::filesystem::path(target).parent_path());
    f.commit();
  }
  EXPECT_EQ(testing::read_file(target), "{\"a\": 1}\n");
  EXPECT_EQ(dir.entries(), 1) << "temporary file left behind";
}

TEST(AtomicFile, AbandonedWriteLeavesNothing) {
  testing::ScratchDir dir;
  const std::string target = dir.file("out.json");
  {
    AtomicFile f(target);
    f.stream() << "partial";
  }
  EXPECT_FALSE(std::filesystem::exists(target));
  EXPECT_EQ(dir.entries(), 0);
}

TEST(AtomicFile, AbandonedWriteKeepsThePreviousFile) {
  testing::ScratchDir dir;
  const std::string target = dir.file("out.json");
  testing::write_file(target, "old");
  {
    AtomicFile f(target);
    f.stream() << "new but unfinished";
  }
  EXPECT_EQ(testing::read_file(target), "old");
  {
    AtomicFile f(target);
    f.stream() << "new";
    f.commit();
  }
  EXPECT_EQ(testing::read_file(target), "new");
}

TEST(AtomicFile, MissingDirectoryThrows) {
  testing::ScratchDir dir;
  EXPECT_THROW(AtomicFile(dir.file("no/such/dir/out.json")), std::runtime_error);
}

TEST(AtomicFile, OutputPathCheckNamesTheProblem) {
  testing::ScratchDir dir;
  EXPECT_EQ(check_output_path(dir.file("out.json")), "");
  EXPECT_EQ(check_output_path("relative.json"), "");
  EXPECT_NE(check_output_path(dir.file("missing/out.json")).find("does not exist"),
            std::string::npos);
  EXPECT_NE(check_output_path(dir.path().string()).find("is a directory"), std::string::npos);
  EXPECT_NE(check_output_path(""), "");
}

}  // namespace
}  // namespace sslrl::app
