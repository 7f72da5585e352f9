#pragma once
/// The IDL text of the wire types, embedded at build time (cmake/EmbedIdlSchemas.cmake), for
/// recordings: MCAP's `omgidl` schema encoding needs self-contained IDL named by the fully
/// qualified type (DESIGN.md §6).

#include <span>
#include <string_view>

namespace triprtd::idl {

/// Self-contained IDL of the file that defines `type_name` (e.g. "triprtd::SensorState"):
/// its `#include`s inlined, include guards removed. Empty if no IDL file defines that type.
std::string_view SchemaText(std::string_view type_name);

/// Every type name SchemaText knows ("triprtd::Health", …), sorted.
std::span<const std::string_view> SchemaTypeNames();

}  // namespace triprtd::idl
