// `jampacker execute PLAN.json --cell CELL [--order ORDER.json] [--no-frm] [--seed N] [-o OUT]`:
// runs a plan on a simulated cell offline (the service's api::ExecutePlan) and writes its events
// as NDJSON, the last line "done" with the summary.
#pragma once

#include <string>
#include <vector>

namespace jp::cli {

int RunExecute(const std::vector<std::string>& args);

}  // namespace jp::cli
