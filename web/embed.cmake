# Writes a C++ source defining jp::service::ViewerAssets() (service/http/handlers_viewer.h) with
# every file of DIR, web/build.mjs's output; no files (an empty table: /viewer/ answers 404) when
# DIR is empty or not given, i.e. when the build had no Node.js. OUT is only touched when its
# content changes. Usage: cmake -DDIR=... -DOUT=... -P embed.cmake
set(arrays "")
set(table "")
set(n 0)
if(DIR AND EXISTS "${DIR}/index.html")
  file(GLOB files RELATIVE "${DIR}" "${DIR}/*")
  list(SORT files)
  foreach(name ${files})
    file(READ "${DIR}/${name}" hex HEX)
    string(REGEX REPLACE "([0-9a-f][0-9a-f])" "'\\\\x\\1'," bytes "${hex}")
    string(APPEND arrays "constexpr char kFile${n}[] = {${bytes} '\\0'};\n")
    string(APPEND table "    {\"${name}\", std::string_view(kFile${n}, sizeof(kFile${n}) - 1)},\n")
    math(EXPR n "${n} + 1")
  endforeach()
endif()
if(n EQUAL 0)
  set(body "std::span<const ViewerAsset> ViewerAssets() { return {}; }")
else()
  set(body "namespace {
${arrays}constexpr ViewerAsset kAssets[] = {
${table}};
}  // namespace

std::span<const ViewerAsset> ViewerAssets() { return kAssets; }")
endif()
if(n EQUAL 0)
  set(from "nothing (built without the viewer)")
else()
  set(from "${DIR}")
endif()
file(WRITE "${OUT}.tmp" "// Generated from ${from} by web/embed.cmake; do not edit.
#include \"service/http/handlers_viewer.h\"

namespace jp::service {

${body}

}  // namespace jp::service
")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")
