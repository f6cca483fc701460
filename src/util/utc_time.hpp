// The current time as files record it: ISO 8601 in UTC, e.g. "2026-12-14T20:03:26Z".
#pragma once

#include <string>

namespace rths {

std::string utc_now();

}  // namespace rths
