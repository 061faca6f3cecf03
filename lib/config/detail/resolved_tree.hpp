#pragma once
/// \file The resolved settings of a document (given or default, SI units) and their YAML form.

#include <string>
#include <string_view>
#include <vector>

namespace p2f::config::detail {

/// One resolved setting.
struct ResolvedEntry {
  std::string path;                 ///< Full key path, sections joined by dots: "psd.diameter".
  std::vector<std::string> values;  ///< The scalar, or the items of a list, as YAML plain text.
  bool is_list = false;             ///< Written as a flow sequence `[a, b]` (also when empty).
  bool is_text = false;             ///< A string setting: written double-quoted and escaped.
  std::string comment;              ///< Written after the value (`# [m]`); empty for none.
};

/// Every setting a document resolved, in the order they were read.
///
/// yaml() nests the dotted paths into mappings (a section's keys stay together even when they
/// were recorded apart), so parsing the text again gives the same settings.
class ResolvedTree {
 public:
  /// Records a setting. A path recorded twice is a programmer error (debug assert).
  void add(ResolvedEntry entry);

  /// The settings in the order recorded.
  const std::vector<ResolvedEntry>& entries() const { return entries_; }

  /// Full key path of every setting ("psd.kind", "psd.diameter", ...), in the order recorded.
  std::vector<std::string> key_paths() const;

  /// The settings as one YAML document, starting with `header` as a comment when not empty.
  std::string yaml(std::string_view header = {}) const;

 private:
  std::vector<ResolvedEntry> entries_;
};

/// A number as the shortest text that reads back as exactly the same double ("0.001", "0.1",
/// "2000", "1e+20"); at most 17 significant digits.
std::string number_text(double value);

}  // namespace p2f::config::detail
