// scenes/error.h: the one error type of scenes/: which file, where in it, what was expected.
//
//   throw scenes::InputError(file, "/camera/path/points/3", "an array of 3 numbers");
//
// `where` is a JSON pointer (RFC 6901, "" for the document root) or a glTF element path
// (`meshes[2].primitives[0]`). what() reads "FILE: WHERE: EXPECTED" (WHERE omitted when empty),
// each part clipped in the middle (clip_for_message) so that a hostile 50 MB key is not echoed
// whole; file(), where() and message() keep the full texts.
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

// The most bytes of one echoed input text in a message (file name, pointer; a message gets twice).
inline constexpr std::size_t kMaxEchoBytes = 240;

// `text` itself when it has at most max_bytes bytes, else its first and last max_bytes / 2 bytes
// around "...(N bytes left out)...".
std::string clip_for_message(const std::string& text, std::size_t max_bytes = kMaxEchoBytes);

// Names longer than this compare as max(|a|, |b|) apart in edit_distance (never "similar"),
// which keeps a hostile key from costing |a| x |b| steps.
inline constexpr std::size_t kMaxEditDistanceName = 256;

// Levenshtein distance (insertions, deletions, substitutions) between two names: what the
// "did you mean" suggestions of shot files and the command line rank candidates by.
std::size_t edit_distance(const std::string& a, const std::string& b);

}  // namespace scenes
