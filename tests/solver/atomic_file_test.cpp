// Atomic writes: the target holds the old content or the new, never a part,
// even when the writer fails or the process is killed mid-write.

#include "solver/io/atomic_file.hpp"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

namespace millsim::io {
namespace {

namespace fs = std::filesystem;

std::string read_file(const fs::path& path)
{
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

fs::path fresh_directory(const std::string& name)
{
  const fs::path dir = fs::temp_directory_path() / ("millsim_atomic_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicFile, ReplacesTheWholeFileAndLeavesNoTemporary)
{
  const fs::path dir = fresh_directory("replace");
  const fs::path target = dir / "summary.json";
  write_text_atomically(target, std::string(10000, 'a'));
  write_text_atomically(target, "short");
  EXPECT_EQ(read_file(target), "short");
  EXPECT_EQ(std::distance(fs::directory_iterator(dir), fs::directory_iterator()), 1);
}

TEST(AtomicFile, AFailingWriterLeavesTheOldFileIntact)
{
  const fs::path dir = fresh_directory("failing");
  const fs::path target = dir / "timeseries.csv";
  write_text_atomically(target, "old complete content\n");
  EXPECT_THROW(write_atomically(target,
                                [](const fs::path& temporary) {
                                  std::ofstream(temporary) << "half of the new";
                                  throw std::runtime_error("disk full");
                                }),
               std::runtime_error);
  EXPECT_EQ(read_file(target), "old complete content\n");
  EXPECT_FALSE(fs::exists(temporary_path_for(target)));
}

TEST(AtomicFile, AProcessKilledMidWriteLeavesTheOldFileIntact)
{
  const fs::path dir = fresh_directory("killed");
  const fs::path target = dir / "results.xdmf";
  write_text_atomically(target, "<complete/>\n");
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    // The child writes part of a large file, then dies as a killed run would.
    write_atomically(target, [](const fs::path& temporary) {
      std::ofstream out(temporary);
      out << std::string(1 << 20, 'x') << std::flush;
      ::raise(SIGKILL);
    });
    ::_exit(0);  // not reached
  }
  int status = 0;
  ASSERT_EQ(::waitpid(child, &status, 0), child);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_EQ(WTERMSIG(status), SIGKILL);
  EXPECT_EQ(read_file(target), "<complete/>\n");
}

}  // namespace
}  // namespace millsim::io
