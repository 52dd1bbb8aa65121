#pragma once
// Writes a whole file so that readers see either the old file or the complete new one, never
// half of it: the content goes to PATH.tmp-PID in the same folder, is fsync'ed and renamed
// over PATH. On any failure the temporary file is removed and PATH is left as it was. For
// outputs made in one go (map exports), not for the streamed track.
#include <string>
#include <string_view>

namespace pdrnav {

// Throws InputError(path, 0, ...) naming the step that failed.
void write_file_atomically(const std::string& path, std::string_view content);

}  // namespace pdrnav
