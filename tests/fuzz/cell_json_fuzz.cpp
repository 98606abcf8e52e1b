// libFuzzer target: a robot cell document (POST /v1/cells, inline cells of an execution) through
// ParseCell: JSON syntax, reference cells, every bounded field. Invariants: a refused document
// names a reason, and an accepted cell survives its own round trip (CellToJson, ParseCell).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "tests/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  jp::api::ValidationErrors errors;
  std::optional<jp::exec::Cell> cell = jp::api::ParseCell(text, &errors);
  if (!cell) {
    if (errors.errors.empty()) jp::fuzz::Fail("cell refused without a reason");
    return 0;
  }
  const std::string written = jp::api::CellToJson(*cell).dump();
  if (!jp::api::ParseCell(written, &errors)) {
    jp::fuzz::Fail("a parsed cell does not read back", errors.Summary() + " in " + written);
  }
  return 0;
}
