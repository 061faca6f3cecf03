#include "io/metadata.hpp"

#include "io/detail/file_format.hpp"

namespace p2f::io {

FileMetadata read_metadata(const std::string& path) {
  detail::QuietErrors quiet;
  detail::Handle file = detail::open_user_file(path);
  return detail::reading_user_file(path, [&] {
    detail::pore2field_format(file.get(), path);
    return detail::read_metadata(file.get());
  });
}

}  // namespace p2f::io
