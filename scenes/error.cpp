#include "scenes/error.h"

namespace scenes {
namespace {

std::string compose(const std::string& file, const std::string& where, const std::string& message) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!where.empty()) s += ": " + where;
  return s + ": " + message;
}

}  // namespace

InputError::InputError(std::string file, std::string where, std::string message)
    : std::runtime_error(compose(file, where, message)), file_(std::move(file)), where_(std::move(where)),
      message_(std::move(message)) {}

}  // namespace scenes
