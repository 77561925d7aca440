// Output files: how bfsim writes into folders it may not own.
#pragma once

#include <filesystem>
#include <string>

namespace bfsim {

// Before a run writes into `dir`: refuses (InputError naming --out) a folder that holds a
// previous run's summary.json unless `force`, in which case that run's outputs are removed first
// so the folder never mixes two runs.
void prepare_output_dir(const std::filesystem::path& dir, bool force);

// Writes `text` to `path` atomically (temporary file in the same folder, then rename).
void write_file_atomically(const std::filesystem::path& path, const std::string& text);

}  // namespace bfsim
