// sensing: the bearing noise model (one of noise_models()) and the sensor's limits.
#include "read_sections.hpp"

#include "bfsim/scenario/noise_models.hpp"
#include <algorithm>

namespace bfsim::scenario_read {

void read_sensing(const Context& ctx, const YNode& n, Scenario& sc) {
  const MapReader m(ctx, n, "sensing",
                    {"noise", "bias_deg", "dropout", "latency", "range", "fov_deg", "occlusion",
                     "switching", "min_neighbours", "frame", "compass"});
  SensingSpec& s = sc.sensing;
  s.present = true;
  if (const YNode nz = m.optional("noise")) {
    // The fields of every model are allowed (those of another model are ignored); the chosen
    // model's are required.
    std::vector<std::string_view> fields{"model"};
    for (const NoiseModelSchema& nms : noise_models()) {
      for (const NoiseParam& p : nms.params) {
        if (std::find(fields.begin(), fields.end(), p.key) == fields.end()) fields.push_back(p.key);
      }
    }
    const MapReader nm(ctx, nz, "sensing.noise", fields);
    const YNode model = nm.required("model");
    ctx.note(model, "sensing.noise.model");
    const std::string k = as_string(ctx, model, "sensing.noise.model");
    const NoiseModelSchema* chosen = find_noise_model(k);
    if (!chosen) ctx.fail(model, "sensing.noise.model", "expected " + noise_model_choices() + ", got " + quoted(k));
    s.noise = chosen->model;
    for (const NoiseParam& p : chosen->params) {
      const std::string path = std::string("sensing.noise.") + p.key;
      s.*p.value = as_number(ctx, nm.required(p.key), path);
    }
  }
  s.bias_deg = number_or(ctx, m, "bias_deg", s.bias_deg);
  s.dropout = number_or(ctx, m, "dropout", s.dropout);
  s.latency = number_or(ctx, m, "latency", s.latency);
  if (const YNode r = m.optional("range")) {
    ctx.note(r, "sensing.range");
    if (!r.is_sequence() || r.size() != 2) ctx.fail(r, "sensing.range", "expected [min, max] in metres (max may be .inf)");
    s.range_min = as_number(ctx, r[0], "sensing.range[0]");
    s.range_max = as_number_or_inf(ctx, r[1], "sensing.range[1]");
  }
  s.fov_deg = number_or(ctx, m, "fov_deg", s.fov_deg);
  if (const YNode o = m.optional("occlusion")) s.occlusion = as_bool(ctx, o, "sensing.occlusion");
  if (const YNode sw = m.optional("switching")) {
    ctx.note(sw, "sensing.switching");
    const std::string k = as_string(ctx, sw, "sensing.switching");
    if (k == "none") {
      s.switching = Switching::none;
    } else if (k == "nearest") {
      s.switching = Switching::nearest;
    } else {
      ctx.fail(sw, "sensing.switching", "expected none or nearest, got " + quoted(k));
    }
  }
  if (const YNode mn = m.optional("min_neighbours")) {
    const long v = as_integer(ctx, mn, "sensing.min_neighbours");
    s.min_neighbours = static_cast<int>(std::clamp<long>(v, 0, 1L << 30));
  }
  if (const YNode fr = m.optional("frame")) {
    ctx.note(fr, "sensing.frame");
    const std::string k = as_string(ctx, fr, "sensing.frame");
    if (k == to_string(Frame::world)) {
      s.frame = Frame::world;
    } else if (k == to_string(Frame::body)) {
      s.frame = Frame::body;
    } else {
      ctx.fail(fr, "sensing.frame", "expected world or body, got " + quoted(k));
    }
  }
  if (const YNode c = m.optional("compass")) {
    ctx.note(c, "sensing.compass");
    const MapReader cm(ctx, c, "sensing.compass", {"bias_deg", "sigma_deg", "drift_deg_s"});
    s.compass.bias_deg = number_or(ctx, cm, "bias_deg", 0);
    s.compass.sigma_deg = number_or(ctx, cm, "sigma_deg", 0);
    s.compass.drift_deg_s = number_or(ctx, cm, "drift_deg_s", 0);
  }
}

}  // namespace bfsim::scenario_read
