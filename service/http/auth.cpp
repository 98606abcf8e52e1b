#include "service/http/auth.h"

#include <openssl/crypto.h>
#include <openssl/rand.h>

#include <array>

#include "service/common/hex.h"
#include "service/http/problem.h"
#include "service/http/rate_limiter.h"
#include "service/http/sha256.h"

namespace jp::service {

Result<std::string> GenerateApiKey() {
  std::array<unsigned char, 32> bytes{};
  if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) {
    return Status::Internal("OpenSSL RAND_bytes failed: no key was made");
  }
  return kApiKeyPrefix +
         HexEncode(std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

std::string ApiKeyDigest(std::string_view key) { return Sha256Hex(key); }

bool ConstantTimeEquals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::optional<std::string_view> BearerToken(std::string_view authorization) {
  constexpr std::string_view kScheme = "bearer";
  if (authorization.size() <= kScheme.size() || authorization[kScheme.size()] != ' ') {
    return std::nullopt;
  }
  for (std::size_t i = 0; i < kScheme.size(); ++i) {
    const char c = authorization[i];
    if ((c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c) != kScheme[i]) return std::nullopt;
  }
  std::string_view token = authorization.substr(kScheme.size());
  while (!token.empty() && token.front() == ' ') token.remove_prefix(1);
  while (!token.empty() && token.back() == ' ') token.remove_suffix(1);  // OWS the parser kept
  if (token.empty() || token.size() > kMaxPresentedKeyBytes) return std::nullopt;
  // RFC 6750 b64token: 1*( ALPHA / DIGIT / "-" / "." / "_" / "~" / "+" / "/" ) *"="
  std::size_t i = 0;
  for (; i < token.size(); ++i) {
    const char c = token[i];
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '-' || c == '.' || c == '_' || c == '~' || c == '+' || c == '/';
    if (!ok) break;
  }
  if (i == 0) return std::nullopt;
  for (; i < token.size(); ++i) {
    if (token[i] != '=') return std::nullopt;
  }
  return token;
}

namespace {

// WWW-Authenticate of a refusal (RFC 6750 3): the realm, and why when a key was presented.
HttpResponse Unauthorized(const std::string& detail, const char* error) {
  HttpResponse res = Problem(401, "unauthorized", detail);
  std::string challenge = "Bearer realm=\"jampacker\"";
  if (error) challenge += std::string(", error=\"") + error + "\"";
  res.SetHeader("WWW-Authenticate", challenge);
  return res;
}

enum class Access { kOpen, kTenant, kAdmin };

Access AccessOf(RouteId route) {
  switch (route) {
    case RouteId::kHealthz:
    case RouteId::kReadyz:
    case RouteId::kOpenApi:
    case RouteId::kViewer: return Access::kOpen;  // static files; the page sends the key to /v1
    case RouteId::kMetrics: return Access::kAdmin;
    default: return Access::kTenant;
  }
}

// The resource kind a route's {id} names, for the ownership check.
enum class Resource { kNone, kJob, kExecution, kSession, kCell };

Resource ResourceOf(RouteId route) {
  switch (route) {
    case RouteId::kGetJob:
    case RouteId::kDeleteJob:
    case RouteId::kCancelJob:
    case RouteId::kJobEvents:
    case RouteId::kGetPackList:
    case RouteId::kGetBinPng:
    case RouteId::kGetBinSvg:
    case RouteId::kCreateExecution: return Resource::kJob;  // the plan job it executes
    case RouteId::kGetExecution:
    case RouteId::kDeleteExecution:
    case RouteId::kCancelExecution:
    case RouteId::kExecutionTrajectory:
    case RouteId::kPostObservation: return Resource::kExecution;
    case RouteId::kGetSession:
    case RouteId::kDeleteSession:
    case RouteId::kSessionArrival:
    case RouteId::kCloseSessionBin: return Resource::kSession;
    case RouteId::kGetCell:
    case RouteId::kDeleteCell: return Resource::kCell;
    default: return Resource::kNone;
  }
}

// 404 when the caller may not see the resource `match` names, or when it does not exist: the
// same answer, given before the handler looks at the body, so neither the status nor the
// wording tells another tenant's id from an unknown one.
std::optional<HttpResponse> CheckOwner(const HandlerContext& ctx, const RequestCaller& caller,
                                       const RouteMatch& match) {
  const Resource resource = ResourceOf(match.id);
  if (resource == Resource::kNone || caller.sees_all) return std::nullopt;
  const std::string& id = match.job_id;
  Result<std::string> owner = Status::NotFound("");
  HttpResponse missing;
  switch (resource) {
    case Resource::kJob:
      owner = ctx.store->OwnerOf(id);
      missing = NoJobProblem(id);
      break;
    case Resource::kExecution:
      owner = ctx.store->OwnerOf(id);
      missing = NoExecutionProblem(id);
      break;
    case Resource::kSession:
      owner = ctx.sessions->OwnerOf(id);
      missing = NoSessionProblem(id);
      break;
    case Resource::kCell:
      owner = ctx.cells->OwnerOf(id);
      missing = NoCellProblem(id);
      break;
    case Resource::kNone: return std::nullopt;
  }
  if (!owner.ok()) {
    if (owner.status().code() == StatusCode::kNotFound) return missing;
    return StoreErrorProblem(owner.status());
  }
  if (!caller.Sees(*owner)) return missing;
  return std::nullopt;
}

}  // namespace

std::optional<HttpResponse> Authorize(const HandlerContext& ctx, HttpRequest& request,
                                      const RouteMatch& match) {
  if (!ctx.keys) return std::nullopt;  // keys off: everyone sees everything, as before keys
  const Access access = AccessOf(match.id);
  if (access == Access::kOpen) return std::nullopt;
  if (!request.HasHeader("Authorization")) {
    return Unauthorized("this server needs an API key: Authorization: Bearer <key>", nullptr);
  }
  std::optional<std::string_view> token = BearerToken(request.Header("Authorization"));
  const char* kInvalid = "the API key is malformed, unknown or revoked";
  if (!token) return Unauthorized(kInvalid, "invalid_token");
  const std::string digest = ApiKeyDigest(*token);
  Result<ApiKeyRecord> key = ctx.keys->FindByHash(digest);
  if (!key.ok()) {
    if (key.status().code() == StatusCode::kNotFound) {
      return Unauthorized(kInvalid, "invalid_token");
    }
    return StoreErrorProblem(key.status());
  }
  // The store found the row by its digest; comparing the digests again, in constant time, keeps
  // a store whose lookup were not exact from ever admitting another key.
  if (!ConstantTimeEquals(key->key_sha256, digest) || !key->active()) {
    return Unauthorized(kInvalid, "invalid_token");
  }
  if (access == Access::kAdmin && key->scope != KeyScope::kAdmin) {
    HttpResponse res = Problem(403, "forbidden", "this route needs a key of scope admin");
    res.SetHeader("WWW-Authenticate",
                  "Bearer realm=\"jampacker\", error=\"insufficient_scope\", scope=\"admin\"");
    return res;
  }
  if (ctx.rate_limiter) {
    if (std::int64_t wait_s = ctx.rate_limiter->RetryAfterSeconds(key->id); wait_s > 0) {
      HttpResponse res =
          Problem(429, "rate-limited",
                  "this API key made too many requests; retry in " + std::to_string(wait_s) + " s");
      res.SetHeader("Retry-After", std::to_string(wait_s));
      return res;
    }
  }
  request.caller = {key->id, key->scope == KeyScope::kAdmin};
  return CheckOwner(ctx, request.caller, match);
}

}  // namespace jp::service
