#pragma once

namespace hopnav {

// Memory budgets in the configuration are MiB (the `*_mb` and `*_mib` keys alike).
inline constexpr double kBytesPerMib = 1024.0 * 1024.0;

}  // namespace hopnav
