// libFuzzer target: read_checkpoint_file (the engine's state and the metadata) on arbitrary bytes
// as an HDF5 file (seed: a checkpoint pore2field wrote). A damaged file may only end in a
// p2f::InputError; what is accepted passes dem::EngineState::validate() (the reader checks it).
#include "core/error.hpp"
#include "fuzz_input_file.hpp"
#include "io/checkpoint_file.hpp"

#include <cstddef>
#include <cstdint>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  p2f::fuzz::prepare_hdf5_once();
  const p2f::fuzz::InputFile file(data, size, "x_checkpoint.h5");
  try {
    p2f::dem::EngineState engine;
    p2f::io::FileMetadata meta;
    p2f::io::read_checkpoint_file(file.path(), engine, meta, [](p2f::io::StateReader&) {});
  } catch (const p2f::InputError&) {
  }
  return 0;
}
