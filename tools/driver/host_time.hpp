// When and where, as the records of a run carry them (checkpoints' /meta, a sweep's run records).
#pragma once

#include <string>

namespace thermodem {

std::string utc_now();    // "2026-12-18T02:48:26Z"
std::string host_name();  // gethostname(), "" when it fails

}  // namespace thermodem
