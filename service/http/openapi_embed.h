// The repository's openapi.yaml, embedded into the binary at build time by
// service/openapi_embed.cmake (re-embedded whenever the file changes).
#pragma once

#include <string_view>

namespace jp::service {

std::string_view OpenApiYaml();  // empty when the file did not exist at build time

}  // namespace jp::service
