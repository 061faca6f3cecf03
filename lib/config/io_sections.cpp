// YAML section of lib/io: `output` (keys = field names, docs/config.md).

#include "config/detail/sections.hpp"

namespace p2f::config::detail {

void read_section(MapReader& r, io::OutputParams& p) {
  r.string("directory", p.directory);
  r.string("name", p.name);
  r.boolean("write_text", p.write_text);
  r.integer("checkpoint_interval", p.checkpoint_interval, AtLeast{0});
  r.finish();
  r.check([&] { p.validate(); });
}

}  // namespace p2f::config::detail
