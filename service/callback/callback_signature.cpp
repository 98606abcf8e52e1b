#include "service/callback/callback_signature.h"

#include <stdexcept>

#include <openssl/evp.h>
#include <openssl/hmac.h>

#include "service/common/hex.h"

namespace jp::service {

std::string HmacSha256Hex(std::string_view key, std::string_view data) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  // Fails only on allocation failure or a broken library: an edge, so an exception.
  if (!HMAC(EVP_sha256(), key.data(), static_cast<int>(key.size()),
            reinterpret_cast<const unsigned char*>(data.data()), data.size(), digest, &size)) {
    throw std::runtime_error("OpenSSL HMAC-SHA256 failed");
  }
  return HexEncode(std::string_view(reinterpret_cast<const char*>(digest), size));
}

std::string CallbackSignature(std::string_view secret, std::int64_t unix_seconds,
                              std::string_view body) {
  const std::string t = std::to_string(unix_seconds);
  std::string signed_text;
  signed_text.reserve(t.size() + 1 + body.size());
  signed_text.append(t).append(".").append(body);
  return "t=" + t + ",v1=" + HmacSha256Hex(secret, signed_text);
}

}  // namespace jp::service
