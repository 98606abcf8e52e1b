// `jampacker pack ORDER [--planner P] [-o PLAN]` (JSON or VMAC XML): plans an order, prints the
// plan, but only a plan that, read back from the very text written, passes the independent checker.
#pragma once

#include <string>
#include <vector>

namespace jp::cli {

int RunPack(const std::vector<std::string>& args);

}  // namespace jp::cli
