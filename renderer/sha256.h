// renderer/sha256.h: SHA-256 (FIPS 180-4) through OpenSSL's libcrypto, as lower-case hex.
//
//   renderer::Sha256 h;
//   h.update(bytes.data(), bytes.size());
//   std::string hex = h.hex_digest();          // 64 characters
//   std::string file_hex = renderer::sha256_file("scene.glb");
//
// Throws renderer::Error when libcrypto fails or a file cannot be read (naming the file).
#pragma once

#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

namespace renderer {

class Sha256 {
 public:
  Sha256();
  ~Sha256();
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(const void* data, std::size_t size);
  void update(std::string_view text) { update(text.data(), text.size()); }
  // The digest of everything passed to update(); the object must not be updated afterwards.
  std::string hex_digest();

 private:
  struct Context;
  std::unique_ptr<Context> ctx_;
};

std::string sha256_hex(std::string_view bytes);
// Hash of a file's bytes, read in blocks.
std::string sha256_file(const std::filesystem::path& path);

}  // namespace renderer
