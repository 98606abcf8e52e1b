// The checker's findings (core/checker.h, which knows no JSON) named by JSON pointers into the
// plan document, e.g. "/bins/0/placements/3: overlaps /bins/0/placements/1".
#pragma once

#include <string>
#include <string_view>

#include "core/check/checker.h"

namespace jp::api {

// `base` is where the plan sits in the document read ("" for a bare plan, "/result" for a job).
// A unit missing from the plan has no place in it: it is named by its order line instead,
// "order /items/2".
std::string PlanPointer(const PlanLocation& at, std::string_view base = "");
std::string ViolationText(const Violation& v, std::string_view base = "");

}  // namespace jp::api
