// `jampacker render PLAN.json --bin K --step N -o bin.png`: a picture of one bin of a plan
// (service/render/), PNG or SVG by the output's extension.
#pragma once

#include <string>
#include <vector>

namespace jp::cli {

int RunRender(const std::vector<std::string>& args);

}  // namespace jp::cli
