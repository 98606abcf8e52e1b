// Job ids: "j" + 32 hex digits, 128 bits from the Env's secure random source. A job id is a
// bearer capability (whoever knows it can read, cancel and delete the job), so it must be
// unguessable, not merely unique.
#pragma once

#include <string>

#include "service/common/env.h"

namespace jp::service {

inline constexpr std::size_t kJobIdRandomBytes = 16;

std::string NewJobId(Env& env);  // thread-safe

}  // namespace jp::service
