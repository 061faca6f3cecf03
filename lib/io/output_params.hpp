#pragma once
/// \file Where and what a run writes (YAML section `output`).

#include <cstdint>
#include <string>

namespace p2f::io {

/// Output options.
struct OutputParams {
  /// Folder for every output file; created when missing. Non-empty.
  std::string directory = "p2f_out";
  /// Stem of the output files: `<name>.h5`, `<name>.xdmf`, `<name>_packing.h5`, `<name>.log`.
  /// A plain file name: non-empty, no '/', not starting with '.'.
  std::string name = "result";
  /// Also write the packing as `x y z r` text (`<name>_packing.txt`).
  bool write_text = true;
  /// Steps between checkpoints (`<name>_checkpoint.h5`, replaced each time) in the stages that
  /// step the engine (settle, consolidation, flow) [-], >= 0; 0: none. `pore2field run
  /// --restart <file>` continues from one bit for bit.
  std::int64_t checkpoint_interval = 20000;

  /// Throws InputError (without location) naming the first rule broken, e.g.
  /// `output.name = a/b (must be a plain file stem without '/'; ...)`.
  void validate() const;
};

}  // namespace p2f::io
