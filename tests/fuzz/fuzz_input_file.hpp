#pragma once
// The fuzzers of file readers: the input bytes as a file on disk (HDF5 opens files by name).
#include "io/results_file.hpp"

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace p2f::fuzz {

/// HDF5's process settings (io::prepare_hdf5_for_process), once per fuzzer process.
inline void prepare_hdf5_once() {
  static const bool prepared = (io::prepare_hdf5_for_process(), true);
  (void)prepared;
}

/// A file holding the fuzzer's bytes, in $TMPDIR (or /tmp), removed when it goes out of scope.
class InputFile {
 public:
  InputFile(const std::uint8_t* data, std::size_t size, const char* name) {
    const char* dir = std::getenv("TMPDIR");
    path_ = std::string(dir && *dir ? dir : "/tmp") + "/p2f_fuzz_" + std::to_string(getpid()) + "_" + name;
    std::FILE* f = std::fopen(path_.c_str(), "wb");
    if (!f || std::fwrite(data, 1, size, f) != size) __builtin_trap();
    std::fclose(f);
  }
  ~InputFile() { std::remove(path_.c_str()); }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace p2f::fuzz
