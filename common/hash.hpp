#pragma once
// SHA-256 (FIPS 180-4), written here so that metrics.json can name its inputs
// and its resolved config by content without an external crypto dependency.
// Streaming: feed bytes in any chunking, the digest is the same.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

namespace trajfuse {

class Sha256 {
 public:
  // Uses the x86 SHA extensions when the CPU has them (5-10x faster on the
  // inputs' hundreds of megabytes); `allow_hardware = false` forces the
  // portable code, so tests can check both give the same digests.
  explicit Sha256(bool allow_hardware = true);
  bool uses_hardware() const { return hardware_; }
  void update(std::string_view bytes);
  // Finishes the digest and returns it as 64 lower-case hex digits. The object
  // must not be updated afterwards.
  std::string hex_digest();

 private:
  void compress(const unsigned char* blocks, std::size_t count);
  bool hardware_ = false;
  std::array<std::uint32_t, 8> state_;
  std::array<unsigned char, 64> buffer_{};
  std::size_t buffered_ = 0;
  std::uint64_t length_ = 0;  // bytes seen
};

std::string sha256_hex(std::string_view bytes, bool allow_hardware = true);
// Hashes a whole file; throws InputError when it cannot be read.
std::string sha256_file(const std::string& path);

}  // namespace trajfuse
