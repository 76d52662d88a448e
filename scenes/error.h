// scenes/error.h: the one error type of scenes/: which file, where in it, what was expected.
//
//   throw scenes::InputError(file, "/camera/path/points/3", "an array of 3 numbers");
//
// `where` is a JSON pointer (RFC 6901, "" for the document root) or a glTF element path
// (`meshes[2].primitives[0]`). what() reads "FILE: WHERE: EXPECTED" (WHERE omitted when empty).
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>

namespace scenes {

class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::string where, std::string message);

  const std::string& file() const { return file_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  std::string file_, where_, message_;
};

// Levenshtein distance (insertions, deletions, substitutions) between two names: what the
// "did you mean" suggestions of shot files and the command line rank candidates by.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace scenes
