// GET /v1/jobs/{id}/bins/{k}.png and .svg: an isometric picture of bin k of a succeeded pack
// job's plan (service/render/), ?step=N for its first N placements in sequence order,
// ?width=PX (64..4096, default 800). 400 for a bad k, step or width, 404 for an unknown job or
// bin, 409 for a job without a plan (as packlist.xml), 503 + Retry-After while other pictures
// hold more than 32 MiB of plan text.
#pragma once

#include <cstdint>

#include "service/http/handlers_context.h"

namespace jp::service {

// A picture holds its stored plan as a JSON document while it is drawn: about 14 bytes of memory
// a byte of plan text (docs/benchmarks.md "Pictures"). At most this much plan text is drawn at
// once (any one picture is always let through), so concurrent pictures of huge plans cannot
// exhaust memory: the others get 503 + Retry-After.
inline constexpr std::int64_t kMaxPlanBytesInFlight = std::int64_t{32} << 20;

// A picture's share of kMaxPlanBytesInFlight, held while it lives; !held() when refused.
class PlanBytesSlot {
 public:
  explicit PlanBytesSlot(std::int64_t bytes);
  ~PlanBytesSlot();
  PlanBytesSlot(const PlanBytesSlot&) = delete;
  PlanBytesSlot& operator=(const PlanBytesSlot&) = delete;
  bool held() const { return held_; }

 private:
  std::int64_t bytes_;
  bool held_ = false;
};

HttpResponse HandleGetBinPicture(const HandlerContext& ctx, const HttpRequest& request,
                                 const RouteMatch& match);

}  // namespace jp::service
