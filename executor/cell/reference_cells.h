// The two reference cells the issue names, in its fixed layout: robot base at the world origin,
// conveyor pick at (0, -1.6, 0.9) m, EUR pallet (1200 x 800) top at z 0.15 m centred at
// (1.5, 0, 0). Kinematics from the KUKA data sheets (OPW parameters as the issue gives them),
// axis speeds from the manufacturer's data sheets (cited in reference_cells.cpp).
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "executor/cell/cell.h"

namespace jp::exec {

// The EUR pallet's deck (ISO 6780: 1200 x 800 mm); its top is at z 0.15 m in the layout.
inline constexpr double kEurPalletLength = 1.2, kEurPalletWidth = 0.8;

Cell KukaKr120R2500Pro();
Cell KukaKr150R3100_2();

// "kr120r2500pro", "kr150r3100-2": the names the API accepts for a reference cell.
std::vector<std::string> ReferenceCellNames();
std::optional<Cell> ReferenceCell(const std::string& name);

}  // namespace jp::exec
