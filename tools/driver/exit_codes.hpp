// The exit codes of every `thermodem` command: the CLI returns them (cli/commands.hpp's
// guarded()), and a sweep reads its child runs' by them.
#pragma once

namespace thermodem {

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;    // the run failed
inline constexpr int kExitBadInput = 2;  // bad input: a file or an option, named on stderr

}  // namespace thermodem
