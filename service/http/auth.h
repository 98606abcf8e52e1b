// API keys on the request path (serve --require-keys). HandleRoute calls Authorize before any
// handler runs; it decides, in this order:
//   1. open routes (/healthz, /readyz, /openapi.yaml) need no key;
//   2. who is calling: no Bearer key, or an unknown or revoked one -> 401 + WWW-Authenticate;
//   3. the scope: /metrics needs an admin key -> 403;
//   4. the key's rate (RateLimiter) -> 429 + Retry-After;
//   5. whose resource the path names: a job, execution, session or cell of another key -> the
//      same 404 as for an id that does not exist (no existence oracle). An admin key sees all.
// It then records the caller on the request, and handlers pass request.caller into the store
// calls that create (the owner) or list (the filter). Without keys it does nothing at all.
//
// Keys are "jpk_" + 64 hex digits (256 bits from OpenSSL's RAND_bytes); only their SHA-256 is
// stored (KeyStore), and a presented key's digest is compared with the stored one in constant
// time.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include "core/model/status.h"
#include "service/http/handlers_context.h"

namespace jp::service {

inline constexpr char kApiKeyPrefix[] = "jpk_";
// A presented key longer than this is refused without hashing it (a key is 68 bytes).
inline constexpr std::size_t kMaxPresentedKeyBytes = 128;

// A new key (kInternal when the random source fails).
Result<std::string> GenerateApiKey();
// The digest a KeyStore keeps for `key`: lower-case hex SHA-256.
std::string ApiKeyDigest(std::string_view key);
// Equal contents, in time that depends only on the lengths (OpenSSL's CRYPTO_memcmp).
bool ConstantTimeEquals(std::string_view a, std::string_view b);
// The token of an "Authorization: Bearer <token>" value (RFC 6750: the scheme is
// case-insensitive, the token one run of token68 characters); nullopt for anything else or a
// token longer than kMaxPresentedKeyBytes.
std::optional<std::string_view> BearerToken(std::string_view authorization);

// The auth hook (see the header comment): nullopt to go on with request.caller set, else the
// response to send instead of the handler's. Runs on the store pool (it reads the key store).
std::optional<HttpResponse> Authorize(const HandlerContext& ctx, HttpRequest& request,
                                      const RouteMatch& match);

}  // namespace jp::service
