#include "atomic_file.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace millsim::io {

namespace fs = std::filesystem;

fs::path temporary_path_for(const fs::path& target)
{
  return target.parent_path() / ("." + target.filename().string() + ".tmp." + std::to_string(::getpid()));
}

namespace {
void sync_to_disk(const fs::path& path, bool directory)
{
  const int fd = ::open(path.c_str(), directory ? O_RDONLY | O_DIRECTORY : O_RDONLY);
  if (fd < 0) throw std::runtime_error("cannot open " + path.string() + " to flush it: " + std::strerror(errno));
  const int rc = ::fsync(fd);
  ::close(fd);
  if (rc != 0 && !directory) throw std::runtime_error("cannot flush " + path.string() + " to disk: " + std::strerror(errno));
}
}  // namespace

void write_atomically(const fs::path& target, const std::function<void(const fs::path&)>& write)
{
  const fs::path temporary = temporary_path_for(target);
  try {
    write(temporary);
    sync_to_disk(temporary, false);
    fs::rename(temporary, target);
  } catch (...) {
    std::error_code ignored;
    fs::remove(temporary, ignored);
    throw;
  }
  // The rename itself is durable once the folder's entry is on disk.
  sync_to_disk(target.parent_path().empty() ? fs::path(".") : target.parent_path(), true);
}

void write_text_atomically(const fs::path& target, const std::string& text)
{
  write_atomically(target, [&](const fs::path& temporary) {
    errno = 0;
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) throw std::runtime_error("cannot write " + target.string() + " (through " + temporary.filename().string() + "): " +
                                       (errno ? std::strerror(errno) : "the stream failed"));
  });
}

}  // namespace millsim::io
