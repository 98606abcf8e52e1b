// `jampacker score ORDER PACKLIST [--json]`: the VMAC as-planned palletizing score of a pack
// list (ours or another tool's) or of a plan, every term per pallet and their mean.
#pragma once

#include <string>
#include <vector>

namespace jp::cli {

int RunScore(const std::vector<std::string>& args);

}  // namespace jp::cli
