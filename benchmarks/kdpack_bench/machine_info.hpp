// Facts about the run that go next to every number: CPU model, date, load, command line.
#pragma once

#include <string>

namespace kdpack::bench {

/// "model name" of the first CPU in /proc/cpuinfo ("unknown" if unreadable).
std::string cpu_model();
/// The current UTC time, ISO 8601 ("2026-12-13T02:10:00Z").
std::string utc_now();
/// The 1-minute load average (0 if unreadable): the machine is shared, so it is reported.
double load_average();
/// argv joined with spaces.
std::string command_line(int argc, char** argv);

} // namespace kdpack::bench
