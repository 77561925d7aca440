// SourceMap: where each field of a scenario was read (file, line, column), for validate()'s and
// the reader's located errors. An open-addressing table over one string of paths: ~140 000
// fields at 10 000 robots without an allocation per field.
#include "bfsim/scenario/scenario.hpp"

#include <functional>
#include <string_view>

namespace bfsim {

namespace {
// A slot of SourceMap's table: 0 when empty, else the high half of the path's hash (a tag that
// spares most probes a look at the path itself) and 1 + the site's index.
std::uint64_t path_hash(std::string_view path) { return std::hash<std::string_view>{}(path); }
std::uint64_t slot_of(std::uint64_t hash, std::size_t site) { return (hash >> 32 << 32) | (site + 1); }
}  // namespace

// The slot holding `path`, or the empty slot where it would go (slots_ must not be empty).
std::size_t SourceMap::probe(std::string_view path, std::uint64_t hash) const {
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t h = hash & mask;; h = (h + 1) & mask) {
    const std::uint64_t s = slots_[h];
    if (s == 0) return h;
    if ((s >> 32) != (hash >> 32)) continue;
    const Site& site = sites_[(s & 0xffffffffu) - 1];
    if (std::string_view(keys_).substr(site.key_offset, site.key_size) == path) return h;
  }
}

const SourceMap::Site* SourceMap::lookup(const std::string& path) const {
  if (slots_.empty()) return nullptr;
  const std::uint64_t s = slots_[probe(path, path_hash(path))];
  return s == 0 ? nullptr : &sites_[(s & 0xffffffffu) - 1];
}

std::optional<Location> SourceMap::find(const std::string& path) const {
  const Site* site = lookup(path);
  if (!site) return std::nullopt;
  return Location{files_[site->file], site->line, site->column};
}

void SourceMap::reserve(std::size_t paths, std::size_t path_bytes) {
  sites_.reserve(paths);
  keys_.reserve(path_bytes);
  std::size_t cap = 64;
  while (cap < 4 * paths) cap *= 2;  // a quarter full with `paths` (a power of two: masks)
  if (cap <= slots_.size()) return;
  slots_.assign(cap, 0);  // and the sites already noted, again
  const std::size_t mask = slots_.size() - 1;
  for (std::size_t k = 0; k < sites_.size(); ++k) {
    const std::string_view key = std::string_view(keys_).substr(sites_[k].key_offset, sites_[k].key_size);
    const std::uint64_t h0 = path_hash(key);
    std::size_t h = h0 & mask;
    while (slots_[h] != 0) h = (h + 1) & mask;
    slots_[h] = slot_of(h0, k);
  }
}

void SourceMap::note(std::string_view path, std::string_view file, int line, int column) {
  const std::uint64_t hash = path_hash(path);
  std::size_t at = 0;  // the empty slot for path
  if (!slots_.empty()) {
    at = probe(path, hash);
    if (slots_[at] != 0) return;  // the first location recorded wins
  }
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
  if (2 * sites_.size() > slots_.size()) {  // at most half full: a new table, a quarter full
    reserve(sites_.size(), 2 * keys_.size());
    return;
  }
  slots_[at] = slot_of(hash, sites_.size() - 1);
}

Location Scenario::location_of(const std::string& path, const std::string& fallback) const {
  if (auto l = locations.find(path)) return *l;
  if (!fallback.empty()) {
    if (auto l = locations.find(fallback)) return *l;
  }
  return {source, 0, 0};
}

}  // namespace bfsim
