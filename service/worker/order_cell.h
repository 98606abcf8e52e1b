// options.cell may name a stored cell (POST /v1/cells) instead of a reference cell: the worker
// resolves it from its cell store, for the job's owner, before planning (the api takes the
// resolved cell, api::PackOptions::stored_cell).
#pragma once

#include <optional>
#include <string>

#include "core/model/status.h"
#include "executor/cell/cell.h"
#include "service/store/cell_store.h"

namespace jp::service {

// The stored cell the order's options.cell names, or nullopt when it names none (no cell, a
// reference cell, or an order that is not valid JSON: PackOrder reports those). A stored id
// that is unknown, owned by another key (when `owner` is not "") or has no cell store here is
// kInvalidArgument "invalid order: /options/cell: ..."; store errors pass through.
Result<std::optional<exec::Cell>> StoredCellOfOrder(const std::string& order_json,
                                                    const std::string& owner, CellStore* cells);

}  // namespace jp::service
