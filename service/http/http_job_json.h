// The job object of the HTTP contract, rendered from a stored Job.
#pragma once

#include <string>
#include <string_view>

#include <nlohmann/json_fwd.hpp>

#include "service/store/job.h"

namespace jp::service {

// Without "result" (lists and event streams).
nlohmann::json JobObject(const Job& job);
// The JSON text; with the stored plan spliced in verbatim as "result" when `with_result` and the
// job succeeded (a plan can be megabytes: it is not re-parsed).
std::string JobJsonText(const Job& job, bool with_result);

// `"<id>.<version>"`, quotes included.
std::string JobEtag(const Job& job);

}  // namespace jp::service
