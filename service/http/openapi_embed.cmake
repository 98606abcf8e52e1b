# Writes a C++ source defining jp::service::OpenApiYaml() with the bytes of IN (empty if IN does
# not exist). Run at every build; OUT is only touched when its content changes, so an unchanged
# openapi.yaml causes no recompile. Usage: cmake -DIN=... -DOUT=... -P openapi_embed.cmake
set(bytes "")
if(EXISTS "${IN}")
  file(READ "${IN}" hex HEX)
  string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
endif()
set(text "// Generated from ${IN} by service/http/openapi_embed.cmake; do not edit.
#include \"service/http/openapi_embed.h\"

namespace jp::service {
namespace {
constexpr char kYaml[] = {${bytes} '\\0'};
}  // namespace

std::string_view OpenApiYaml() { return std::string_view(kYaml, sizeof(kYaml) - 1); }

}  // namespace jp::service
")
file(WRITE "${OUT}.tmp" "${text}")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
