#include "core/types.hpp"

namespace p2f {

bool Box::is_valid() const {
  const Vec3 s = size();
  return lo.allFinite() && hi.allFinite() && (s.array() > 0.0).all();
}

}  // namespace p2f
