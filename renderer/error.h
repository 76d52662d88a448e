// renderer/error.h: the renderer's one exception type.
// Thrown for Embree device/scene errors and for failed image writes; `what()` names the file or
// the Embree call and the reason. Never thrown from inside a parallel tile loop.
#pragma once

#include <stdexcept>
#include <string>

namespace renderer {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace renderer
