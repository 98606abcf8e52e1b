#include "service/worker/order_cell.h"

#include <nlohmann/json.hpp>

#include "api/cell_json.h"
#include "api/order_json.h"
#include "executor/cell/reference_cells.h"

namespace jp::service {

Result<std::optional<exec::Cell>> StoredCellOfOrder(const std::string& order_json,
                                                    const std::string& owner, CellStore* cells) {
  const nlohmann::json doc = nlohmann::json::parse(order_json, nullptr, false);
  if (!doc.is_object()) return std::optional<exec::Cell>();
  const auto options = doc.find("options");
  if (options == doc.end() || !options->is_object()) return std::optional<exec::Cell>();
  const auto cell = options->find("cell");
  if (cell == options->end() || !cell->is_string()) return std::optional<exec::Cell>();
  const std::string id = cell->get<std::string>();
  if (exec::ReferenceCell(id) || !api::IsStoredCellId(id)) return std::optional<exec::Cell>();
  const Status unknown =
      Status::InvalidArgument("invalid order: /options/cell: no stored cell " + id);
  if (!cells) return unknown;
  Result<CellRecord> record = cells->Get(id);
  if (!record.ok()) {
    return record.status().code() == StatusCode::kNotFound ? unknown : record.status();
  }
  if (!owner.empty() && record->owner != owner) return unknown;  // not told apart from unknown
  api::ValidationErrors errors;
  std::optional<exec::Cell> parsed = api::ParseCell(record->cell_json, &errors);
  if (!parsed) return Status::Internal("stored cell " + id + " does not read back");
  return parsed;
}

}  // namespace jp::service
