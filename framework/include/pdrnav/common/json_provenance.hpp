#pragma once
// The fields every JSON document pdrnav writes starts with, so a script can tell what wrote it
// and what vocabulary it follows: "format_version" (this document layout; bumped when a field is
// renamed or removed, never for an added one) and "pdrnav_version".
#include "pdrnav/common/json_writer.hpp"

namespace pdrnav {

inline constexpr int kJsonFormatVersion = 1;

// Call right after begin_object() of the top-level object.
void write_json_provenance(JsonWriter& w);

}  // namespace pdrnav
