// The rows of a sweep folder merged into results.csv, and per grid point into aggregate.csv and
// aggregate.md; SHA-256 for the scenario fingerprints; Student's t for the intervals.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include "bfsim/app/sweep.hpp"
#include "bfsim/io/files.hpp"
#include "sweep_internal.hpp"

namespace bfsim {

namespace fs = std::filesystem;

// ---- SHA-256 (FIPS 180-4) -----------------------------------------------------------------

std::string sha256_hex(const std::string& bytes) {
  static constexpr std::array<std::uint32_t, 64> k = {
      0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
      0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
      0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
      0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
      0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
      0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
      0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
      0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
      0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
      0xc67178f2};
  std::array<std::uint32_t, 8> h = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                                    0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  std::string msg = bytes;
  const std::uint64_t bits = static_cast<std::uint64_t>(bytes.size()) * 8;
  msg += static_cast<char>(0x80);
  while (msg.size() % 64 != 56) msg += '\0';
  for (int b = 7; b >= 0; --b) msg += static_cast<char>((bits >> (8 * b)) & 0xff);
  auto rotr = [](std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); };
  for (std::size_t off = 0; off < msg.size(); off += 64) {
    std::array<std::uint32_t, 64> w{};
    for (int t = 0; t < 16; ++t) {
      w[t] = 0;
      for (int b = 0; b < 4; ++b)
        w[t] = (w[t] << 8) | static_cast<unsigned char>(msg[off + 4 * t + b]);
    }
    for (int t = 16; t < 64; ++t) {
      const std::uint32_t s0 = rotr(w[t - 15], 7) ^ rotr(w[t - 15], 18) ^ (w[t - 15] >> 3);
      const std::uint32_t s1 = rotr(w[t - 2], 17) ^ rotr(w[t - 2], 19) ^ (w[t - 2] >> 10);
      w[t] = w[t - 16] + s0 + w[t - 7] + s1;
    }
    std::array<std::uint32_t, 8> v = h;
    for (int t = 0; t < 64; ++t) {
      const std::uint32_t S1 = rotr(v[4], 6) ^ rotr(v[4], 11) ^ rotr(v[4], 25);
      const std::uint32_t ch = (v[4] & v[5]) ^ (~v[4] & v[6]);
      const std::uint32_t t1 = v[7] + S1 + ch + k[t] + w[t];
      const std::uint32_t S0 = rotr(v[0], 2) ^ rotr(v[0], 13) ^ rotr(v[0], 22);
      const std::uint32_t mj = (v[0] & v[1]) ^ (v[0] & v[2]) ^ (v[1] & v[2]);
      const std::uint32_t t2 = S0 + mj;
      v = {t1 + t2, v[0], v[1], v[2], v[3] + t1, v[4], v[5], v[6]};
    }
    for (int i = 0; i < 8; ++i) h[i] += v[i];
  }
  std::string out;
  char b[9];
  for (std::uint32_t x : h) {
    std::snprintf(b, sizeof b, "%08x", x);
    out += b;
  }
  return out;
}

double student_t975(int dof) {
  static constexpr double table[] = {0,     12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365,
                                     2.306, 2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131,
                                     2.120, 2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069,
                                     2.064, 2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return NAN;
  if (dof <= 30) return table[dof];
  const double z = 1.959964, n = dof;  // Cornish-Fisher expansion, < 1e-3 off beyond 30
  return z + (z * z * z + z) / (4 * n) +
         (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

namespace {

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream b;
  b << in.rdbuf();
  return b.str();
}

std::string num(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}

struct Stats {
  int n = 0;
  double mean = NAN, lo = NAN, hi = NAN, median = NAN, min = NAN, max = NAN;
};

Stats stats(std::vector<double> x) {
  Stats s;
  s.n = static_cast<int>(x.size());
  if (x.empty()) return s;
  std::sort(x.begin(), x.end());
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / s.n;
  s.min = x.front();
  s.max = x.back();
  s.median = s.n % 2 ? x[s.n / 2] : 0.5 * (x[s.n / 2 - 1] + x[s.n / 2]);
  if (s.n >= 2) {
    double ss = 0;
    for (double v : x) ss += (v - s.mean) * (v - s.mean);
    const double half =
        student_t975(s.n - 1) * std::sqrt(ss / (s.n - 1)) / std::sqrt(static_cast<double>(s.n));
    s.lo = s.mean - half;
    s.hi = s.mean + half;
  } else {
    s.lo = s.hi = s.mean;
  }
  return s;
}

std::string cell(double v) {
  return std::isnan(v) ? "" : num(v);
}

const char* const kMetrics[] = {"error_at_T",
                                "error_final",
                                "convergence_time",
                                "min_separation",
                                "min_separation_over_gamma",
                                "min_clearance",
                                "contacts",
                                "gamma_violations",
                                "max_control_norm",
                                "wall_seconds"};

}  // namespace

GatherResult gather_sweep(const fs::path& out) {
  GatherResult g;
  std::error_code ec;
  if (!fs::exists(out / "columns.csv", ec) || !fs::exists(out / "sweep.json", ec)) {
    throw InputError({out.string(), 0, 0}, "DIR",
                     "not a sweep folder (no columns.csv / sweep.json)");
  }
  std::string header_line = read_all(out / "columns.csv");
  const std::vector<std::string> header = split_csv_line(header_line);
  nlohmann::json info;
  try {
    info = nlohmann::json::parse(read_all(out / "sweep.json"));
  } catch (const std::exception& e) {
    throw InputError({(out / "sweep.json").string(), 0, 0}, "",
                     std::string("unreadable: ") + e.what());
  }
  g.total = info.value("runs", 0);
  const int axes = info.value("axes", 0);
  const std::string name = info.value("name", std::string("sweep"));

  // Rows: whole files written atomically; anything else (a torn or foreign file) is dropped.
  std::map<int, std::vector<std::string>> rows;
  for (const auto& e : fs::directory_iterator(out / "rows", ec)) {
    const fs::path p = e.path();
    if (p.extension() != ".csv") continue;
    const std::string stem = p.stem().string();
    if (stem.empty() || !std::all_of(stem.begin(), stem.end(), ::isdigit) || stem.size() > 9)
      continue;
    const int id = std::stoi(stem);
    const std::string text = read_all(p);
    const auto nl = text.find('\n');
    std::vector<std::string> f;
    if (nl != std::string::npos && nl + 1 == text.size()) f = split_csv_line(text.substr(0, nl));
    if (f.size() != header.size() || f[0] != stem || id >= g.total) {
      g.dropped.push_back(p.string());
      continue;
    }
    rows[id] = std::move(f);
  }
  auto col = [&](const std::string& c) -> int {
    const auto it = std::find(header.begin(), header.end(), c);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int c_status = col("status"), c_conv = col("converged"), c_c13 = col("condition13_holds"),
            c_gv = col("gamma_violations");

  std::string results = header_line;
  for (const auto& [id, f] : rows) {
    results += csv_line(f);
    ++g.finished;
    if (f[c_status] != "completed") ++g.failed;
  }
  write_file_atomically(out / "results.csv", results);

  // Per grid point.
  std::map<int, std::vector<const std::vector<std::string>*>> by_point;
  for (const auto& [id, f] : rows) by_point[std::stoi(f[1])].push_back(&f);
  std::vector<std::string> ah = {"point"};
  for (int a = 0; a < axes; ++a) ah.push_back(header[3 + a]);
  for (const char* c : {"runs", "completed", "failed", "converged_fraction", "condition13_fraction",
                        "gamma_violated_fraction"}) {
    ah.push_back(c);
  }
  for (const char* m : kMetrics) {
    for (const char* s : {"_n", "_mean", "_ci95_lo", "_ci95_hi", "_median", "_min", "_max"})
      ah.push_back(std::string(m) + s);
  }
  std::string agg = csv_line(ah);
  std::string md =
      "# Sweep " + name + "\n\n" + std::to_string(g.finished) + " of " + std::to_string(g.total) +
      " runs finished, " + std::to_string(g.failed) +
      " failed. Fractions are over all finished runs of a "
      "grid point; metrics over its completed runs (convergence_time over those that converged); "
      "95 % interval: mean +- t(0.975, n-1) s / sqrt(n).\n\n";
  std::string point_cols;
  for (int a = 0; a < axes; ++a) point_cols += " " + header[3 + a] + " |";
  md += "| point |" + point_cols + " runs | failed | converged | (13) holds | below gamma |\n|---|";
  for (int a = 0; a <= axes; ++a) md += "---|";
  md += "---|---|---|---|\n";
  std::map<std::string, std::string> metric_md;
  for (const auto& [p, list] : by_point) {
    std::vector<std::string> f = {std::to_string(p)};
    for (int a = 0; a < axes; ++a) f.push_back((*list.front())[3 + a]);
    int completed = 0, converged = 0, c13 = 0, violated = 0;
    for (const auto* r : list) {
      if ((*r)[c_status] == "completed") ++completed;
      if ((*r)[c_conv] == "1") ++converged;
      if ((*r)[c_c13] == "1") ++c13;
      if (!(*r)[c_gv].empty() && (*r)[c_gv] != "0") ++violated;
    }
    const double n = static_cast<double>(list.size());
    f.push_back(std::to_string(list.size()));
    f.push_back(std::to_string(completed));
    f.push_back(std::to_string(list.size() - completed));
    f.push_back(num(converged / n));
    f.push_back(num(c13 / n));
    f.push_back(num(violated / n));
    std::string prow = "| " + std::to_string(p) + " |";
    for (int a = 0; a < axes; ++a) prow += " " + f[1 + a] + " |";
    md += prow + " " + std::to_string(list.size()) + " | " +
          std::to_string(list.size() - completed) + " | " + num(converged / n) + " | " +
          num(c13 / n) + " | " + num(violated / n) + " |\n";
    for (const char* m : kMetrics) {
      const int c = col(m);
      std::vector<double> xs;
      for (const auto* r : list) {
        if (c < 0 || (*r)[c_status] != "completed" || (*r)[c].empty()) continue;
        try {
          xs.push_back(std::stod((*r)[c]));
        } catch (const std::exception&) {
        }
      }
      const Stats s = stats(xs);
      f.push_back(std::to_string(s.n));
      for (double v : {s.mean, s.lo, s.hi, s.median, s.min, s.max}) f.push_back(cell(v));
      metric_md[m] += prow + " " + std::to_string(s.n) + " | " + cell(s.mean) + " | [" +
                      cell(s.lo) + ", " + cell(s.hi) + "] | " + cell(s.median) + " | " +
                      cell(s.min) + " | " + cell(s.max) + " |\n";
    }
    agg += csv_line(f);
  }
  for (const char* m : kMetrics) {
    md += "\n## " + std::string(m) + "\n\n| point |" + point_cols +
          " n | mean | 95 % interval | median | min | max |\n|---|";
    for (int a = 0; a < axes; ++a) md += "---|";
    md += "---|---|---|---|---|---|\n" + metric_md[m];
  }
  write_file_atomically(out / "aggregate.csv", agg);
  write_file_atomically(out / "aggregate.md", md);
  return g;
}

}  // namespace bfsim
