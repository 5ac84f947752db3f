#pragma once
// Streaming SHA-256 over OpenSSL's EVP interface, so uploads are hashed while they are
// written instead of being read back. OpenSSL stays out of this header.

#include <cstddef>
#include <memory>
#include <span>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX

namespace seampath::artifacts {

class Sha256 {
 public:
  // Throws std::runtime_error only if OpenSSL cannot allocate or initialise a digest context.
  Sha256();
  ~Sha256();
  Sha256(Sha256&&) noexcept;
  Sha256& operator=(Sha256&&) noexcept;
  Sha256(const Sha256&) = delete;
  Sha256& operator=(const Sha256&) = delete;

  void update(std::span<const std::byte> data);
  void update(std::string_view data);

  // The digest of everything fed so far as 64 lowercase hex digits; the hasher is then reset
  // and can hash a new message.
  std::string finish();

 private:
  struct CtxDeleter {
    void operator()(evp_md_ctx_st* ctx) const noexcept;
  };
  std::unique_ptr<evp_md_ctx_st, CtxDeleter> ctx_;
};

// One-shot: the 64-hex-digit SHA-256 of `data`.
std::string sha256_hex(std::string_view data);

}  // namespace seampath::artifacts
