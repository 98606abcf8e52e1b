#include "core/space/support.h"

#include "core/space/bin_contents.h"

namespace jp {

void SetFinalSupport(std::vector<Placement>& placements, const std::optional<Box>& deck) {
  BinContents bin(deck);
  for (const Placement& p : placements) bin.Add(BoxAt(p.position, p.size), 0);
  for (Placement& p : placements) p.support = bin.SupportFraction(BoxAt(p.position, p.size));
}

}  // namespace jp
