#include "bfsim/expect.hpp"

#include "bfsim/report.hpp"

#include <cstdio>
#include <sstream>

namespace bfsim {

namespace {

std::string num(double v) { return format_g(v, 6); }

std::string xml_escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      default: o += c;
    }
  }
  return o;
}

}  // namespace

bool ScenarioOutcome::passed() const {
  if (!error.empty()) return false;
  for (const auto& c : checks) {
    if (!c.pass) return false;
  }
  return true;
}

std::vector<CheckResult> evaluate(const Model& m, const Summary& s) {
  const Expectation& e = m.scenario.expect;
  std::vector<CheckResult> out;
  auto at_most = [&](const char* name, const std::optional<double>& measured, double limit,
                     double slack) {
    out.push_back({name, measured ? num(*measured) : "none", "<= " + num(limit),
                   measured && *measured <= limit + slack});
  };
  auto at_least = [&](const char* name, double measured, double limit) {
    out.push_back({name, num(measured), ">= " + num(limit), measured >= limit});
  };
  if (e.convergence_time_max) {
    at_most("convergence_time", s.convergence_time, *e.convergence_time_max,
            m.scenario.controller.tick * (1 + 1e-9));
  }
  if (e.error_at_T_max) at_most("error_at_T", s.error_at_T, *e.error_at_T_max, 0);
  if (e.error_final_max) at_most("error_final", s.error_final, *e.error_final_max, 0);
  if (e.min_separation_min) at_least("min_separation", s.min_separation, *e.min_separation_min);
  if (e.min_clearance_min) at_least("min_clearance", s.min_clearance, *e.min_clearance_min);
  if (e.max_control_norm_max) {
    at_most("max_control_norm", s.max_control_norm, *e.max_control_norm_max, 0);
  }
  if (e.contacts_max) {
    at_most("contacts", static_cast<double>(s.contacts), static_cast<double>(*e.contacts_max), 0);
  }
  if (e.gamma_violations_max) {
    at_most("gamma_violations", static_cast<double>(s.gamma_violations),
            static_cast<double>(*e.gamma_violations_max), 0);
  }
  if (s.status != "completed") out.push_back({"status", s.status, "completed", false});
  return out;
}

std::string junit_xml(const std::vector<ScenarioOutcome>& outcomes) {
  int tests = 0, failures = 0, errors = 0, skipped = 0;
  for (const auto& o : outcomes) {
    if (!o.error.empty()) {
      ++tests;
      ++errors;
    } else if (o.skipped) {
      ++tests;
      ++skipped;
    } else {
      for (const auto& c : o.checks) {
        ++tests;
        if (!c.pass) ++failures;
      }
    }
  }
  std::ostringstream x;
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<testsuites name=\"bfsim\" tests=\"" << tests << "\" failures=\"" << failures
    << "\" errors=\"" << errors << "\" skipped=\"" << skipped << "\">\n";
  for (const auto& o : outcomes) {
    const std::string suite = xml_escape(o.scenario);
    x << "  <testsuite name=\"" << suite << "\" file=\"" << xml_escape(o.path) << "\" time=\""
      << num(o.wall_seconds) << "\">\n";
    if (!o.error.empty()) {
      x << "    <testcase classname=\"" << suite << "\" name=\"load\">\n"
        << "      <error message=\"" << xml_escape(o.error) << "\"/>\n    </testcase>\n";
    } else if (o.skipped) {
      x << "    <testcase classname=\"" << suite << "\" name=\"expect\">\n"
        << "      <skipped message=\"no expect block\"/>\n    </testcase>\n";
    }
    for (const auto& c : o.checks) {
      x << "    <testcase classname=\"" << suite << "\" name=\"" << xml_escape(c.check) << "\">";
      if (!c.pass) {
        x << "\n      <failure message=\"" << xml_escape(c.check + " = " + c.measured + ", expected " +
                                                   c.expected)
          << "\"/>\n    ";
      }
      x << "</testcase>\n";
    }
    x << "  </testsuite>\n";
  }
  x << "</testsuites>\n";
  return x.str();
}

}  // namespace bfsim
