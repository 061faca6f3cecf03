// Checkpoint files (layout in checkpoint_file.hpp): the engine state and the loop's state, each
// written and read through its fields' description (state_file.hpp).
#include "io/checkpoint_file.hpp"

#include "io/atomic_file.hpp"
#include "io/detail/file_format.hpp"
#include "io/detail/hdf5_data.hpp"

#include <fmt/format.h>

namespace p2f::io {

using detail::Handle;

void write_checkpoint_file(const std::string& path, const dem::EngineState& engine, const FileMetadata& meta,
                           const std::function<void(StateWriter& root)>& write_run) {
  detail::QuietErrors quiet;
  try {
    engine.validate();
  } catch (const InputError& e) {
    throw InputError(fmt::format("{}: {}", path, e.what()));
  }
  try {
    AtomicFile out(path);
    Handle file = detail::create_file(out.temp_path());
    detail::write_header(file.get(), detail::checkpoint_format, meta, detail::checkpoint_format_version);
    StateWriter root(file.get(), "");
    describe(engine, root);
    write_run(root);
    file.close();
    out.commit();
  } catch (const detail::Hdf5Error& e) {
    throw RunError(fmt::format("cannot write '{}': {}", path, e.what()));
  }
}

void read_checkpoint_file(const std::string& path, dem::EngineState& engine, FileMetadata& meta,
                          const std::function<void(StateReader& root)>& read_run) {
  detail::QuietErrors quiet;
  Handle file = detail::open_user_file(path);
  detail::reading_user_file(path, [&] {
    const std::string format = detail::pore2field_format(file.get(), path);
    if (format != detail::checkpoint_format)
      throw input_error({path}, "/@format", format, fmt::format("must be \"{}\"", detail::checkpoint_format));
    StateReader root(file.get(), path, "");
    describe(engine, root);
    try {
      engine.validate();
    } catch (const InputError& e) {
      throw InputError(fmt::format("{}: {}", path, e.what()));
    }
    read_run(root);
    meta = detail::read_metadata(file.get());
  });
}

}  // namespace p2f::io
