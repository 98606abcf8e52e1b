#include "service/http/sha256.h"

#include <stdexcept>

#include <openssl/evp.h>

#include "service/common/hex.h"

namespace jp::service {

namespace {

// EVP fails only on allocation failure or a broken library: an edge, so an exception.
void Require(int ok, const char* what) {
  if (ok != 1) throw std::runtime_error(std::string("OpenSSL SHA-256: ") + what + " failed");
}

}  // namespace

void Sha256::FreeContext::operator()(evp_md_ctx_st* ctx) const { EVP_MD_CTX_free(ctx); }

Sha256::Sha256() : ctx_(EVP_MD_CTX_new()) {
  if (!ctx_) throw std::runtime_error("OpenSSL SHA-256: EVP_MD_CTX_new failed");
  Require(EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr), "EVP_DigestInit_ex");
}

Sha256::~Sha256() = default;

void Sha256::Update(std::string_view data) {
  if (data.empty()) return;
  Require(EVP_DigestUpdate(ctx_.get(), data.data(), data.size()), "EVP_DigestUpdate");
}

std::array<std::uint8_t, 32> Sha256::Finish() {
  std::array<std::uint8_t, 32> digest{};
  unsigned int length = 0;
  Require(EVP_DigestFinal_ex(ctx_.get(), digest.data(), &length), "EVP_DigestFinal_ex");
  if (length != digest.size()) throw std::runtime_error("OpenSSL SHA-256: unexpected length");
  return digest;
}

std::string Sha256Hex(std::string_view data) {
  Sha256 sha;
  sha.Update(data);
  const std::array<std::uint8_t, 32> digest = sha.Finish();
  return HexEncode({reinterpret_cast<const char*>(digest.data()), digest.size()});
}

}  // namespace jp::service
