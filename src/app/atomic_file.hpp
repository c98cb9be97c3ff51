#pragma once
// An output file that appears whole or not at all: written to a temporary file in the same
// directory (so the final rename stays on one file system and is atomic), renamed over the
// target on commit(), and removed if the writer fails or is destroyed before committing.

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>

namespace sslrl::app {

class AtomicFile {
 public:
  // Opens the temporary file; throws std::runtime_error if it cannot be created.
  explicit AtomicFile(std::filesystem::path target);
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  std::ostream& stream() { return out_; }
  const std::filesystem::path& target() const { return target_; }
  const std::filesystem::path& temp_path() const { return temp_; }

  // Flushes, closes and renames the temporary file to the target; throws std::runtime_error
  // (and removes the temporary file) if any of it fails.
  void commit();

 private:
  void discard() noexcept;

  std::filesystem::path target_;
  std::filesystem::path temp_;
  std::ofstream out_;
  bool committed_ = false;
};

// Opens the AtomicFile for a --json option; on failure prints "sslrl: error: --json: ..."
// to stderr and returns null (the command then exits 1).
std::unique_ptr<AtomicFile> open_json_output(const std::string& path);

// Empty if `path` can be an output file (its directory exists, it is not a directory); else
// one line saying why not. For option checks, before any work is done.
std::string check_output_path(const std::string& path);

}  // namespace sslrl::app
