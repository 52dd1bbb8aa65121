#include "pdrnav/common/json_provenance.hpp"

#include "pdrnav/version.hpp"

namespace pdrnav {

void write_json_provenance(JsonWriter& w) {
  w.field("format_version", kJsonFormatVersion).field("pdrnav_version", kVersion);
}

}  // namespace pdrnav
