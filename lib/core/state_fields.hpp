#pragma once
/// \file One description of a state struct's fields, which every code that walks the state uses:
/// the engine's snapshot compare, the size checks of its validation, and the checkpoint writer
/// and reader (io/detail/state_io.hpp). Adding a field to a state struct is one line in its
/// describe(); nothing else lists the fields.
///
/// A described struct S has, found by argument-dependent lookup beside S,
///
///     template <class Self, class V>
///       requires state::Of<Self, S>
///     void describe(Self& s, V& v) {
///       v.field("position", s.position, "m", state::Per::sphere);  // a leaf: name, units, extent
///       v.group("walls", s.walls);                                  // a described member
///       v.optional("mesh", s.mesh);                                 // a described std::optional
///     }
///
/// Self is S or const S, so the same description serves the visitors that read a state (write,
/// compare) and the ones that fill it (read). Leaves are Real, Vec3, bool, integers, enums with
/// an `enum_names(E)` beside them, std::string, std::array<Real, N> and std::vector of Real,
/// Vec3, integers or std::vector<Real> (a table of rows of equal length). Units are SI strings
/// ("1" when dimensionless); `Per` says which count a vector's length must equal.

#include "core/types.hpp"

#include <array>
#include <concepts>
#include <cstddef>
#include <cstring>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace p2f::state {

/// Self is the described type S, const or not.
template <class Self, class S>
concept Of = std::same_as<std::remove_const_t<Self>, S>;

/// What a vector leaf's length must equal.
enum class Per {
  one,              ///< A scalar or a fixed-size leaf (Vec3, std::array).
  sphere,           ///< One per sphere.
  sphere_plus_one,  ///< N + 1 (the start offsets of a gather index).
  pair,             ///< One per sphere-sphere contact slot.
  wall_contact,     ///< One per sphere-wall contact slot.
  any,              ///< Any length (its rule, if any, is checked where the state is used).
};

/// The counts a state's `Per` extents refer to.
struct Extents {
  std::size_t spheres = 0, pairs = 0, wall_contacts = 0;
  /// The required length for `per`, or -1 for Per::one and Per::any.
  std::ptrdiff_t of(Per per) const {
    switch (per) {
      case Per::sphere: return static_cast<std::ptrdiff_t>(spheres);
      case Per::sphere_plus_one: return static_cast<std::ptrdiff_t>(spheres + 1);
      case Per::pair: return static_cast<std::ptrdiff_t>(pairs);
      case Per::wall_contact: return static_cast<std::ptrdiff_t>(wall_contacts);
      default: return -1;
    }
  }
  static std::string_view name(Per per) {
    switch (per) {
      case Per::sphere: return "one per sphere";
      case Per::sphere_plus_one: return "N + 1 for the N spheres";
      case Per::pair: return "one per sphere-sphere slot";
      case Per::wall_contact: return "one per sphere-wall slot";
      default: return "any";
    }
  }
};

/// Dotted path of the leaf being visited ("walls.box.lo").
class Path {
 public:
  std::string of(std::string_view name) const { return prefix_ + std::string(name); }
  void push(std::string_view name) {
    stack_.push_back(prefix_.size());
    prefix_ += name;
    prefix_ += '.';
  }
  void pop() {
    prefix_.resize(stack_.back());
    stack_.pop_back();
  }

 private:
  std::string prefix_;
  std::vector<std::size_t> stack_;
};

// ---- bitwise equality of leaves ----------------------------------------------

inline bool same_bits(Real a, Real b) { return std::memcmp(&a, &b, sizeof a) == 0; }
inline bool same_bits(const Vec3& a, const Vec3& b) {
  return same_bits(a[0], b[0]) && same_bits(a[1], b[1]) && same_bits(a[2], b[2]);
}
template <class T>
  requires std::integral<T> || std::is_enum_v<T>
bool same_bits(T a, T b) {
  return a == b;
}
inline bool same_bits(const std::string& a, const std::string& b) { return a == b; }

/// Records the first leaf in which two states differ: the leaves of `b` are collected by
/// address first, then those of `a` are compared with them in the same order.
class Differ {
 public:
  template <class S>
  std::string first_difference(const S& a, const S& b) {
    Collect c;
    describe(b, c);
    other_ = std::move(c.leaves);
    next_ = 0;
    describe(a, *this);
    return where_;
  }

  // Once a difference is found the walk stops looking (after a presence mismatch of an
  // optional the two leaf lists are no longer aligned).
  template <class T>
  void field(std::string_view name, const T& a, const char*, Per = Per::one) {
    if (!where_.empty()) return;
    compare(path_.of(name), a, *static_cast<const T*>(other_[next_++]));
  }
  template <class S>
  void group(std::string_view name, const S& a) {
    path_.push(name);
    describe(a, *this);
    path_.pop();
  }
  template <class S>
  void optional(std::string_view name, const std::optional<S>& a) {
    if (!where_.empty()) return;
    const bool b_has = *static_cast<const bool*>(other_[next_++]);
    if (a.has_value() != b_has) where_ = path_.of(name) + " (present in one only)";
    else if (a) group(name, *a);
  }

 private:
  /// Leaf addresses of a state in visiting order; an optional adds the address of a bool.
  struct Collect {
    std::vector<const void*> leaves;
    std::vector<std::unique_ptr<bool>> flags;
    template <class T>
    void field(std::string_view, const T& v, const char*, Per = Per::one) {
      leaves.push_back(&v);
    }
    template <class S>
    void group(std::string_view, const S& s) {
      describe(s, *this);
    }
    template <class S>
    void optional(std::string_view, const std::optional<S>& s) {
      flags.push_back(std::make_unique<bool>(s.has_value()));
      leaves.push_back(flags.back().get());
      if (s) describe(*s, *this);
    }
  };

  template <class T>
  void compare(const std::string& name, const T& a, const T& b) {
    if (!same_bits(a, b)) where_ = name;
  }
  template <class T, std::size_t N>
  void compare(const std::string& name, const std::array<T, N>& a, const std::array<T, N>& b) {
    for (std::size_t i = 0; i < N && where_.empty(); ++i) compare(name + "[" + std::to_string(i) + "]", a[i], b[i]);
  }
  template <class T>
  void compare(const std::string& name, const std::vector<T>& a, const std::vector<T>& b) {
    if (a.size() != b.size()) {
      where_ = name + " (size " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) + ")";
      return;
    }
    for (std::size_t i = 0; i < a.size() && where_.empty(); ++i)
      compare(name + "[" + std::to_string(i) + "]", a[i], b[i]);
  }

  std::vector<const void*> other_;
  std::size_t next_ = 0;
  Path path_;
  std::string where_;
};

/// Name and index of the first leaf in which `a` and `b` differ bit for bit (e.g.
/// "pairs.shear[17]"), or an empty string when they are identical (doubles compared by their
/// bits: -0 differs from 0, equal NaNs are equal).
template <class S>
std::string first_difference(const S& a, const S& b) {
  return Differ{}.first_difference(a, b);
}

/// Finds the first vector leaf whose length is not the one its `Per` asks for.
class ExtentCheck {
 public:
  explicit ExtentCheck(const Extents& extents) : extents_(extents) {}

  template <class T>
  void field(std::string_view name, const T& v, const char*, Per per = Per::one) {
    if constexpr (requires { v.size(); typename T::allocator_type; }) {
      const std::ptrdiff_t want = extents_.of(per);
      if (broken_.empty() && want >= 0 && static_cast<std::ptrdiff_t>(v.size()) != want) {
        broken_ = path_.of(name);
        found_ = v.size();
        want_ = static_cast<std::size_t>(want);
        per_ = per;
      }
    }
  }
  template <class S>
  void group(std::string_view name, const S& s) {
    path_.push(name);
    describe(s, *this);
    path_.pop();
  }
  template <class S>
  void optional(std::string_view name, const std::optional<S>& s) {
    if (s) group(name, *s);
  }

  /// The first leaf of the wrong length ("" when none), its length and the required one.
  const std::string& broken() const { return broken_; }
  std::size_t found() const { return found_; }
  std::size_t wanted() const { return want_; }
  Per per() const { return per_; }

 private:
  Extents extents_;
  Path path_;
  std::string broken_;
  std::size_t found_ = 0, want_ = 0;
  Per per_ = Per::one;
};

}  // namespace p2f::state

namespace p2f {

template <class Self, class V>
  requires state::Of<Self, Box>
void describe(Self& b, V& v) {
  v.field("lo", b.lo, "m");
  v.field("hi", b.hi, "m");
}

}  // namespace p2f
