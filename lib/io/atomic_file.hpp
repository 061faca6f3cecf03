#pragma once
/// \file Atomic file replacement: write to a temporary file beside the target, then rename.
///
/// A crash or an exception never leaves a half-written file under the final name, and an
/// existing file under the final name survives until the new one is complete.

#include <string>

namespace p2f::io {

/// A temporary path that becomes `final_path` on commit().
class AtomicFile {
 public:
  /// Reserves `<dir>/.<name>.tmp-<pid>-<counter>` beside `final_path`. Creates the parent
  /// folder when missing (InputError if it cannot).
  explicit AtomicFile(std::string final_path);
  /// Removes the temporary file unless committed or kept.
  ~AtomicFile();
  AtomicFile(const AtomicFile&) = delete;
  AtomicFile& operator=(const AtomicFile&) = delete;

  /// Where to write.
  const std::string& temp_path() const { return temp_; }
  const std::string& final_path() const { return final_; }
  /// fsyncs and renames the temporary onto the final path (RunError on failure).
  void commit();
  /// Instead of deleting the temporary on destruction, renames it to `keep_path` (used to keep
  /// partial results of a failed run under a different name).
  void keep_on_failure(std::string keep_path) { keep_ = std::move(keep_path); }

 private:
  std::string final_;
  std::string temp_;
  std::string keep_;
  bool committed_ = false;
};

/// Writes `contents` to `path` atomically.
void write_text_file_atomically(const std::string& path, const std::string& contents);

}  // namespace p2f::io
