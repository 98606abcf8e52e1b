// Job ids: "j" + 24 random hex digits (96 bits), URL-safe and unguessable enough to be unique.
#pragma once

#include <string>

namespace jp::service {

std::string NewJobId();  // thread-safe

}  // namespace jp::service
