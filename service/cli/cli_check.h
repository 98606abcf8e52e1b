// `jampacker check ORDER.json PLAN.json`: verifies a plan (ours or anyone's) against its order.
#pragma once

#include <string>
#include <vector>

namespace jp::cli {

int RunCheck(const std::vector<std::string>& args);

}  // namespace jp::cli
