#pragma once
// Every output file is written under a temporary name in the same folder,
// flushed to disk, and renamed over the target: rename(2) is atomic within a
// file system, so a reader (or a killed run) sees the old file or the new
// one, never half of one.

#include <filesystem>
#include <functional>
#include <string>

namespace millsim::io {

// Calls write(temporary_path), then fsyncs and renames it to target. If write
// throws, the temporary is removed and target is left as it was.
void write_atomically(const std::filesystem::path& target, const std::function<void(const std::filesystem::path&)>& write);

void write_text_atomically(const std::filesystem::path& target, const std::string& text);

// The temporary name used for target: hidden, in the same folder, unique per process.
std::filesystem::path temporary_path_for(const std::filesystem::path& target);

}  // namespace millsim::io
