#pragma once
namespace edwards {
// Recorded in every output file so a result can be traced to the code that made it. Defined in a
// generated source file (version.cpp.in) so that a new commit recompiles one file, not the tree.
extern const char* const code_version;
inline constexpr const char* code_name = "edwards";
}  // namespace edwards
