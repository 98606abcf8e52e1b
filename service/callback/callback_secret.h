// The secret that signs callbacks (--callback-secret-file; by default beside the database).
#pragma once

#include <string>

#include "core/model/status.h"
#include "service/common/env.h"

namespace jp::service {

inline constexpr std::size_t kMinCallbackSecretBytes = 32;

// The file's text without surrounding whitespace: that text, as bytes, is the HMAC key. A
// missing file is created (mode 0600, never overwritten) holding 32 random bytes as 64 hex
// digits and a newline. kInvalidArgument when it is unreadable or shorter than
// kMinCallbackSecretBytes.
Result<std::string> LoadOrCreateCallbackSecret(const std::string& path, Env& env);

}  // namespace jp::service
