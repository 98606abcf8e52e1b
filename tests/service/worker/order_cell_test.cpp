// options.cell naming a stored cell: resolved from the cell store for the job's owner.
#include "service/worker/order_cell.h"

#include <gtest/gtest.h>

#include "api/cell_json.h"
#include "executor/cell/reference_cells.h"
#include "service/store/memory_cell_store.h"

namespace jp::service {
namespace {

std::string OrderNaming(const std::string& cell) {
  return R"({"bin":{"size":[1200,800,1000]},"items":[{"sku":"A","size":[400,300,200]}],
             "options":{"cell":")" +
         cell + "\"}}";
}

TEST(StoredCellOfOrder, ResolvesTheOwnersStoredCellOnly) {
  MemoryCellStore cells;
  exec::Cell kuka = exec::KukaKr120R2500Pro();
  kuka.approach_height = 0.15;  // not the reference cell's: the stored document is what counts
  Result<CellRecord> stored = cells.Create(api::CellToJson(kuka).dump(), 1, "key-a");
  ASSERT_TRUE(stored.ok());

  Result<std::optional<exec::Cell>> mine =
      StoredCellOfOrder(OrderNaming(stored->id), "key-a", &cells);
  ASSERT_TRUE(mine.ok()) << mine.status().ToString();
  ASSERT_TRUE(mine->has_value());
  EXPECT_DOUBLE_EQ((*mine)->approach_height, 0.15);
  // Keys off (owner ""): any stored cell.
  EXPECT_TRUE(StoredCellOfOrder(OrderNaming(stored->id), "", &cells)->has_value());

  for (const auto& [order, owner] :
       {std::pair{OrderNaming(stored->id), "key-b"},
        std::pair{OrderNaming("c00000000000000000000000000000000"), "key-a"}}) {
    Result<std::optional<exec::Cell>> refused = StoredCellOfOrder(order, owner, &cells);
    ASSERT_FALSE(refused.ok());
    EXPECT_EQ(refused.status().code(), StatusCode::kInvalidArgument);
    EXPECT_NE(refused.status().message().find("/options/cell"), std::string::npos);
  }
  EXPECT_FALSE(StoredCellOfOrder(OrderNaming(stored->id), "key-a", nullptr).ok());
  // No stored cell named: nothing to resolve (PackOrder judges the rest).
  for (const std::string& order :
       {OrderNaming("kr120r2500pro"), std::string(R"({"bin":{"size":[1,1,1]}})"),
        std::string("not json"), OrderNaming("nope")}) {
    Result<std::optional<exec::Cell>> none = StoredCellOfOrder(order, "key-a", &cells);
    ASSERT_TRUE(none.ok()) << order;
    EXPECT_FALSE(none->has_value()) << order;
  }
}

}  // namespace
}  // namespace jp::service
