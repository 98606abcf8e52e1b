// Structured logs: one JSON object per line on stderr, written whole under a lock so lines from
// different threads never interleave.
#pragma once

#include <cstdint>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace jp::service {

// Adds "ts" (RFC 3339 UTC, milliseconds) and "level" to `fields` and writes the line.
void LogJson(const std::string& level, nlohmann::json fields);

// RFC 3339 UTC with milliseconds, "2026-12-14T04:10:27.123Z".
std::string FormatTimestampMs(std::int64_t unix_ms);
std::int64_t NowUnixMs();

}  // namespace jp::service
