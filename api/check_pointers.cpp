#include "api/check_pointers.h"

namespace jp::api {

std::string PlanPointer(const PlanLocation& at, std::string_view base) {
  const std::string b(base);
  using Kind = PlanLocation::Kind;
  switch (at.kind) {
    case Kind::kPlacement:
      return b + "/bins/" + std::to_string(at.bin) + "/placements/" + std::to_string(at.index);
    case Kind::kBin: return b + "/bins/" + std::to_string(at.bin);
    case Kind::kUnpacked: return b + "/unpacked/" + std::to_string(at.index);
    case Kind::kItem: return "order /items/" + std::to_string(at.index);
    case Kind::kVolumeLowerBound: return b + "/stats/volume_lower_bound";
    case Kind::kTopDownBuildable: return b + "/stats/top_down_buildable";
  }
  return b;  // unreachable: every kind is handled above
}

std::string ViolationText(const Violation& v, std::string_view base) {
  std::string out = PlanPointer(v.where, base) + ": " + v.message;
  if (v.other) out += " " + PlanPointer(*v.other, base);
  return out + v.tail;
}

}  // namespace jp::api
