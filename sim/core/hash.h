#pragma once
// The one text hash of the project: run keys, input hashes and sweep identities.

#include <string>

namespace gearsim {

/// FNV-1a 64 of `text`, as 16 lower-case hex digits. Not cryptographic: it names results.
std::string HashText(const std::string& text);

}  // namespace gearsim
