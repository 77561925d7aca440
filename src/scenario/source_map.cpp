// SourceMap: where each field of a scenario was read (file, line, column), for validate()'s and
// the reader's located errors. One string of paths and an array of sites, appended to in reading
// order; no index (see the class).
#include "bfsim/scenario/scenario.hpp"

#include <cstring>
#include <string_view>

namespace bfsim {

// The first site recorded for `path`, by a scan in recording order: lookups are few (validate()'s
// two `given` checks, and a located error), ~2 ms at 100 000 robots (1.4 million paths) each,
// where a hash index cost 0.4 s of the parse to build (a table of 64 MB, a cache miss per path).
const SourceMap::Site* SourceMap::lookup(const std::string& path) const {
  const char* keys = keys_.data();
  for (const Site& site : sites_) {
    if (site.key_size == path.size() && std::memcmp(keys + site.key_offset, path.data(), path.size()) == 0) {
      return &site;
    }
  }
  return nullptr;
}

std::optional<Location> SourceMap::find(const std::string& path) const {
  const Site* site = lookup(path);
  if (!site) return std::nullopt;
  return Location{files_[site->file], site->line, site->column};
}

void SourceMap::reserve(std::size_t paths, std::size_t path_bytes) {
  sites_.reserve(paths);
  keys_.reserve(path_bytes);
}

void SourceMap::note(std::string_view path, std::string_view file, int line, int column) {
  std::size_t f = files_.size();
  // Few distinct files (the scenario and each --set argument); the latest is the likeliest.
  for (std::size_t k = files_.size(); k-- > 0;) {
    if (files_[k] == file) {
      f = k;
      break;
    }
  }
  if (f == files_.size()) files_.emplace_back(file);
  sites_.push_back({static_cast<std::uint32_t>(f), static_cast<std::uint32_t>(keys_.size()),
                    static_cast<std::uint32_t>(path.size()), line, column});
  keys_ += path;
}

Location Scenario::location_of(const std::string& path, const std::string& fallback) const {
  if (auto l = locations.find(path)) return *l;
  if (!fallback.empty()) {
    if (auto l = locations.find(fallback)) return *l;
  }
  return {source, 0, 0};
}

}  // namespace bfsim
