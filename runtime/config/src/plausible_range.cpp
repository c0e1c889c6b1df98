#include "rmpc/config/plausible_range.h"

#include <fmt/format.h>

namespace rmpc::config {

std::string PlausibleRange::describe() const {
  return fmt::format("{}{}, {}]{}{}", lower_open ? "(" : "[", lower, upper, unit.empty() ? "" : " ",
                     unit);
}

}  // namespace rmpc::config
