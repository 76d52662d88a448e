#include "scenes/error.h"

#include <algorithm>
#include <vector>

namespace scenes {
namespace {

std::string compose(const std::string& file, const std::string& where, const std::string& message) {
  std::string s = file.empty() ? std::string("<input>") : file;
  if (!where.empty()) s += ": " + where;
  return s + ": " + message;
}

}  // namespace

std::string clip_for_message(const std::string& text, std::size_t max_bytes) {
  if (text.size() <= max_bytes) return text;
  const std::size_t keep = max_bytes / 2;
  std::string out = text.substr(0, keep);
  out += "...(";
  out += std::to_string(text.size() - 2 * keep);
  out += " bytes left out)...";
  out += text.substr(text.size() - keep);
  return out;
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  if (a.size() > kMaxEditDistanceName || b.size() > kMaxEditDistanceName) return std::max(a.size(), b.size());
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

InputError::InputError(std::string file, std::string where, std::string message)
    : std::runtime_error(compose(clip_for_message(file), clip_for_message(where), clip_for_message(message, 2 * kMaxEchoBytes))),
      file_(std::move(file)), where_(std::move(where)), message_(std::move(message)) {}

}  // namespace scenes
