// The one idiom for validating options. Every component's Options struct has, beside it, a
// free function
//
//   void check(const XOptions& o, const base::OptionCheck& c);
//
// that states each field's limits with c.range(...) / c.require(...) and hands nested option
// structs on with c.nested("field", o.field). Constructors call base::validate(options,
// "scope") before they reserve anything; the first field out of range throws
// std::invalid_argument naming its whole path, value and limits, e.g.
// "controller option localization.registration.climb.min_step_m = 0 is out of range [1e-06, 1]".
#pragma once

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>

namespace magellan::controller::base {

class OptionCheck {
 public:
  explicit OptionCheck(std::string path) : path_(std::move(path)) {}

  // lo <= v <= hi (NaN fails).
  template <typename T>
  void range(std::string_view field, T v, T lo, T hi) const {
    if constexpr (std::is_floating_point_v<T>) {
      if (std::isfinite(v) && v >= lo && v <= hi) return;
    } else {
      if (v >= lo && v <= hi) return;
    }
    std::ostringstream s;
    s << path_ << '.' << field << " = " << v << " is out of range [" << lo << ", " << hi << "]";
    throw std::invalid_argument(s.str());
  }
  // A condition between fields; `what` says what must hold.
  void require(bool ok, std::string_view field, std::string_view what) const {
    if (!ok) fail(field, std::string(what));
  }
  // Checks a nested options struct through its own check().
  template <typename O>
  void nested(std::string_view field, const O& sub) const {
    check(sub, OptionCheck(path_ + "." + std::string(field)));
  }

  [[noreturn]] void fail(std::string_view field, const std::string& what) const {
    throw std::invalid_argument(path_ + "." + std::string(field) + ": " + what);
  }

 private:
  std::string path_;
};

// Throws std::invalid_argument when options break their limits; returns them otherwise, so
// a constructor can validate in its initializer list.
template <typename O>
const O& validate(const O& options, std::string_view scope) {
  check(options, OptionCheck(std::string(scope)));
  return options;
}

}  // namespace magellan::controller::base
