// Robot cells (README "Robot executor"): POST /v1/cells (a cell document, or {"reference":
// name, ...overrides}) -> 201 + Location; GET /v1/cells/{id}; GET /v1/cells (newest first,
// paged); DELETE /v1/cells/{id}. A cell object is {"id", "created_at", "cell": <the full document>,
// "offset": <the FRM offset learned by its executions>}.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "service/http/handlers_context.h"

namespace jp::service {

inline constexpr std::size_t kMaxCellBodyBytes = 64 * 1024;  // README "Limits"

HttpResponse HandleCreateCell(const HandlerContext& ctx, const HttpRequest& request);
HttpResponse HandleGetCell(const HandlerContext& ctx, const std::string& id);
HttpResponse HandleListCells(const HandlerContext& ctx, const HttpRequest& request);
// DELETE /v1/cells/{id}: 204; 404 unknown (or another tenant's: auth.h); 409 cell-in-use while
// an execution of it is queued or running (its offset would be written to a cell that is gone).
HttpResponse HandleDeleteCell(const HandlerContext& ctx, const std::string& id);

// The cell object of the contract.
nlohmann::ordered_json CellObject(const CellRecord& record);

}  // namespace jp::service
