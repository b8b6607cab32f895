// The report of a results folder (report.hpp): Markdown tables, SVG plots, the targets.
#include "mvnplan/harness/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "mvnplan/geometry/error.hpp"
#include "mvnplan/harness/results.hpp"
#include "mvnplan/harness/verify.hpp"

namespace mvnplan::harness {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr double kInf = std::numeric_limits<double>::infinity();

std::string fmt(double v, const char* f = "%.3g") {
  if (std::isinf(v)) return "never";
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

double median(std::vector<double> v) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return std::isnan(x); }), v.end());
  if (v.empty()) return kNaN;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : (v[n / 2 - 1] + v[n / 2]) / 2;
}

struct Data {
  RunMeta meta;
  std::vector<RunRecord> records;
  std::vector<std::string> maps, planners;  // in suite order
  std::set<std::string> reference;
  std::map<std::string, std::string> kind_of;
  std::map<std::string, std::string> algorithm_of;  // OMPL planners: the algorithm
  // best length per (map, query) over every successful path.
  std::map<std::pair<std::string, int>, double> best;
  std::map<std::pair<std::string, int>, double> bound;
};

Data load(const fs::path& dir) {
  Data d;
  read_results(dir, d.meta, d.records);
  for (const auto& m : d.meta.maps) d.maps.push_back(m.at("name").get<std::string>());
  for (const auto& p : d.meta.planners) {
    const std::string id = p.at("id").get<std::string>();
    d.planners.push_back(id);
    d.kind_of[id] = p.at("kind").get<std::string>();
    if (p.value("reference", false)) d.reference.insert(id);
    for (const auto& kv : p.at("settings")) {
      if (kv[0] == "algorithm") d.algorithm_of[id] = kv[1].get<std::string>();
    }
  }
  for (const auto& r : d.records) {
    const auto key = std::make_pair(r.map, r.query);
    if (r.reference) {
      if (r.success) d.bound[key] = r.length_m;
      continue;
    }
    if (!r.success || !std::isfinite(r.length_m)) continue;
    auto it = d.best.find(key);
    if (it == d.best.end() || r.length_m < it->second) d.best[key] = r.length_m;
  }
  return d;
}

bool is_ompl(const Data& d, const std::string& id) { return d.kind_of.at(id) == "ompl"; }
bool is_mvn(const Data& d, const std::string& id) { return d.kind_of.at(id).rfind("mvn", 0) == 0; }

/// Seconds until the run had a path within `factor` of the query's best length (+inf: never).
double time_to_within(const Data& d, const RunRecord& r, double factor) {
  if (!r.success) return kInf;
  const auto it = d.best.find({r.map, r.query});
  if (it == d.best.end()) return kInf;
  const double target = factor * it->second * (1 + 1e-12);
  double t = kInf;
  // OMPL's intermediate solutions: their cost is the path length for the curve spaces and at
  // least it for turn_in_place (length + weighted turns), so cost <= target implies length <= target.
  for (const auto& [time, cost] : r.progress) {
    if (std::isfinite(cost) && cost <= target) {
      t = time;
      break;
    }
  }
  if (r.length_m <= target) t = std::min(t, std::isfinite(r.time_final_s) ? r.time_final_s : r.time_total_s);
  return t;
}

std::vector<const RunRecord*> runs_of(const Data& d, const std::string& map, const std::string& planner) {
  std::vector<const RunRecord*> out;
  for (const auto& r : d.records) {
    if (r.map == map && r.planner == planner) out.push_back(&r);
  }
  return out;
}

int queries_of(const Data& d, const std::string& map) {
  for (const auto& m : d.meta.maps) {
    if (m.at("name") == map) return static_cast<int>(m.at("queries").size());
  }
  return 0;
}

struct Row {
  int ok = 0, total = 0;
  std::map<std::string, int> other;
  double first_ms = kNaN, final_ms = kNaN, cold_ms = kNaN, length_ratio = kNaN, length_m = kNaN, rotations = kNaN,
         cusps = kNaN, turned = kNaN, clear_min = kNaN, clear_mean = kNaN, mc = kNaN, memory = kNaN, t105_ms = kNaN;
  double length_ratio_max = kNaN;  ///< the worst length / best over the successful runs
};

Row summarise(const Data& d, const std::string& map, const std::string& planner) {
  Row row;
  std::vector<double> first, final, cold, ratio, length, rot, cusp, turned, cmin, cmean, mc, mem, t105;
  for (const auto* r : runs_of(d, map, planner)) {
    ++row.total;
    mem.push_back(r->memory_mib);
    if (!r->success) {
      ++row.other[r->status];
      t105.push_back(kInf);
      continue;
    }
    ++row.ok;
    first.push_back(r->time_first_s * 1000);
    final.push_back(r->time_final_s * 1000);
    cold.push_back(r->model_ms + r->time_first_s * 1000);
    length.push_back(r->length_m);
    const auto b = d.best.find({r->map, r->query});
    if (!r->reference && b != d.best.end()) ratio.push_back(r->length_m / b->second);
    if (r->reference) {
      const auto lb = d.best.find({r->map, r->query});
      if (lb != d.best.end()) ratio.push_back(r->length_m / lb->second);
    }
    rot.push_back(r->rotations);
    cusp.push_back(r->cusps);
    turned.push_back(r->turned_rad);
    cmin.push_back(r->clearance_min_m);
    cmean.push_back(r->clearance_mean_m);
    mc.push_back(r->mc_rate);
    t105.push_back(r->reference ? kNaN : time_to_within(d, *r, 1.05) * 1000);
  }
  row.first_ms = median(first);
  row.final_ms = median(final);
  row.cold_ms = median(cold);
  row.length_ratio = median(ratio);
  if (!ratio.empty()) row.length_ratio_max = *std::max_element(ratio.begin(), ratio.end());
  row.length_m = median(length);
  row.rotations = median(rot);
  row.cusps = median(cusp);
  row.turned = median(turned);
  row.clear_min = median(cmin);
  row.clear_mean = median(cmean);
  row.mc = median(mc);
  row.memory = median(mem);
  row.t105_ms = median(t105);
  return row;
}

std::string others(const Row& row) {
  std::string s;
  for (const auto& [k, v] : row.other) s += (s.empty() ? "" : ", ") + k + " " + std::to_string(v);
  return s;
}

std::string summary_table(const Data& d, const std::string& map) {
  std::ostringstream s;
  s << "| planner | success | other outcomes | first solution ms | final solution ms | within 1.05x best ms | "
       "cold ms (model + first) | length m | length / best | worst length / best | rotations | cusps | turned rad | min clearance m | "
       "mean clearance m | Monte Carlo success | memory MiB |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& p : d.planners) {
    const Row r = summarise(d, map, p);
    if (r.total == 0) continue;
    const bool ref = d.reference.count(p) > 0;
    s << "| " << p << (ref ? " (bound)" : "") << " | " << r.ok << "/" << r.total << " | " << others(r) << " | "
      << fmt(r.first_ms) << " | " << fmt(r.final_ms) << " | " << (ref ? "-" : fmt(r.t105_ms)) << " | "
      << (is_mvn(d, p) ? fmt(r.cold_ms) : "-") << " | " << fmt(r.length_m, "%.2f") << " | "
      << fmt(r.length_ratio, "%.3f") << " | " << (ref ? "-" : fmt(r.length_ratio_max, "%.3f")) << " | "
      << (ref ? "-" : fmt(r.rotations, "%.0f")) << " | "
      << (ref ? "-" : fmt(r.cusps, "%.0f")) << " | " << (ref ? "-" : fmt(r.turned, "%.2f")) << " | "
      << fmt(r.clear_min, "%.3f") << " | " << fmt(r.clear_mean, "%.3f") << " | " << fmt(r.mc, "%.2f") << " | "
      << fmt(r.memory, "%.1f") << " |\n";
  }
  return s.str();
}

// ---- SVG plots: one panel per map, one bar per planner (median; whisker min..max) ----

struct Series {
  std::string planner;
  std::vector<double> values;
};

std::string escape(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '&') o += "&amp;";
    else o += c;
  }
  return o;
}

std::string plot(const Data& d, const std::string& title, const std::string& unit, bool log_scale,
                 const std::function<double(const RunRecord&)>& value, bool only_success) {
  const double label_w = 190, plot_w = 520, bar_h = 14, gap = 4, panel_gap = 36;
  std::vector<std::pair<std::string, std::vector<Series>>> panels;
  double lo = kInf, hi = -kInf;
  for (const auto& map : d.maps) {
    std::vector<Series> list;
    for (const auto& p : d.planners) {
      if (d.reference.count(p)) continue;
      Series s{p, {}};
      for (const auto* r : runs_of(d, map, p)) {
        if (only_success && !r->success) continue;
        const double v = value(*r);
        if (std::isfinite(v) && (!log_scale || v > 0)) s.values.push_back(v);
      }
      for (double v : s.values) lo = std::min(lo, v), hi = std::max(hi, v);
      list.push_back(std::move(s));
    }
    panels.emplace_back(map, std::move(list));
  }
  if (!std::isfinite(lo)) lo = 0, hi = 1;
  if (!log_scale) lo = std::min(lo, 0.0);
  if (hi <= lo) hi = lo + 1;
  const auto xpos = [&](double v) {
    const double t = log_scale ? (std::log10(v) - std::log10(lo)) / (std::log10(hi) - std::log10(lo) + 1e-12)
                               : (v - lo) / (hi - lo);
    return label_w + std::clamp(t, 0.0, 1.0) * plot_w;
  };
  double height = 40;
  for (const auto& [map, list] : panels) height += panel_gap + static_cast<double>(list.size()) * (bar_h + gap);
  height += 40;
  std::ostringstream s;
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << label_w + plot_w + 80 << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"10\" y=\"20\" font-size=\"14\">" << escape(title) << " (" << escape(unit)
    << (log_scale ? ", log scale" : "") << "; bar: median, line: min to max" << (only_success ? ", successful runs" : "")
    << ")</text>\n";
  double y = 40;
  for (const auto& [map, list] : panels) {
    y += panel_gap;
    s << "<text x=\"10\" y=\"" << y - 8 << "\" font-weight=\"bold\">" << escape(map) << "</text>\n";
    for (const auto& series : list) {
      s << "<text x=\"" << label_w - 6 << "\" y=\"" << y + bar_h - 3 << "\" text-anchor=\"end\">" << escape(series.planner)
        << "</text>\n";
      if (!series.values.empty()) {
        const double med = median(series.values);
        const double mn = *std::min_element(series.values.begin(), series.values.end());
        const double mx = *std::max_element(series.values.begin(), series.values.end());
        const std::string colour = is_mvn(d, series.planner) ? "#d62" : "#48c";
        const double x0 = log_scale ? label_w : xpos(std::max(lo, 0.0));
        s << "<rect x=\"" << x0 << "\" y=\"" << y << "\" width=\"" << std::max(1.0, xpos(med) - x0) << "\" height=\""
          << bar_h << "\" fill=\"" << colour << "\"/>\n";
        s << "<line x1=\"" << xpos(mn) << "\" x2=\"" << xpos(mx) << "\" y1=\"" << y + bar_h / 2 << "\" y2=\""
          << y + bar_h / 2 << "\" stroke=\"black\"/>\n";
        s << "<text x=\"" << xpos(mx) + 4 << "\" y=\"" << y + bar_h - 3 << "\">" << fmt(med) << "</text>\n";
      } else {
        s << "<text x=\"" << label_w + 4 << "\" y=\"" << y + bar_h - 3 << "\" fill=\"#888\">no data</text>\n";
      }
      y += bar_h + gap;
    }
  }
  // Axis ticks.
  y += 12;
  for (int k = 0; k <= 4; ++k) {
    const double v = log_scale ? std::pow(10.0, std::log10(lo) + k * (std::log10(hi) - std::log10(lo)) / 4)
                               : lo + k * (hi - lo) / 4;
    s << "<text x=\"" << xpos(v) << "\" y=\"" << y << "\" text-anchor=\"middle\">" << fmt(v) << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// ---- length against time: one point per successful run, every planner ----

// x: time to the path reported (ms, log scale: the first solution; OMPL's final one, whose
// length is the one recorded), y: length / the best length any planner found
// on the query (the runs above `y_max` drawn at the top edge, as triangles); a cross per
// planner at its medians. Colours by planner, a legend.
std::string length_time_plot(const Data& d) {
  const double left = 60, top = 44, plot_w = 560, plot_h = 360, legend_w = 240;
  struct Point {
    double t, ratio;
  };
  std::vector<std::pair<std::string, std::vector<Point>>> series;
  double t_lo = kInf, t_hi = -kInf, r_hi = 1.0;
  for (const auto& p : d.planners) {
    if (d.reference.count(p)) continue;
    std::vector<Point> pts;
    for (const auto& r : d.records) {
      if (r.planner != p || !r.success || !std::isfinite(r.length_m)) continue;
      const auto it = d.best.find({r.map, r.query});
      // The time the reported path was there (OMPL's optimising planners improve until their
      // limit: the length plotted is the final one).
      const double t = (std::isfinite(r.time_final_s) && r.time_final_s > 0 ? r.time_final_s : r.time_first_s) * 1000;
      if (it == d.best.end() || !(t > 0) || !std::isfinite(t)) continue;
      pts.push_back({t, r.length_m / it->second});
      t_lo = std::min(t_lo, t), t_hi = std::max(t_hi, t), r_hi = std::max(r_hi, r.length_m / it->second);
    }
    series.emplace_back(p, std::move(pts));
  }
  if (!std::isfinite(t_lo)) t_lo = 1, t_hi = 10;
  t_lo = std::pow(10.0, std::floor(std::log10(t_lo)));
  t_hi = std::pow(10.0, std::ceil(std::log10(t_hi)));
  if (t_hi <= t_lo) t_hi = 10 * t_lo;
  const double y_max = std::min(1.5, std::max(1.05, std::ceil(r_hi * 20) / 20));
  const auto xpos = [&](double t) {
    return left + std::clamp((std::log10(t) - std::log10(t_lo)) / (std::log10(t_hi) - std::log10(t_lo)), 0.0, 1.0) * plot_w;
  };
  const auto ypos = [&](double r) { return top + plot_h - std::clamp((r - 1.0) / (y_max - 1.0), 0.0, 1.0) * plot_h; };
  static const char* const kColours[] = {"#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd", "#8c564b",
                                         "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939",
                                         "#8c6d31", "#843c39", "#7b4173", "#3182bd", "#31a354", "#756bb1"};
  constexpr size_t kColourCount = sizeof kColours / sizeof kColours[0];
  std::ostringstream s;
  const double height = std::max(top + plot_h + 50, top + 16.0 * static_cast<double>(series.size()) + 20);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << left + plot_w + legend_w + 20 << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"11\">\n";
  s << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"10\" y=\"16\" font-size=\"14\">Length / best length of the query (any planner) against the time "
       "to the path reported</text>\n<text x=\"10\" y=\"31\">ms, log scale; a dot per successful run, a cross at each "
       "planner's medians, a triangle at the top: beyond the scale</text>\n";
  s << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_w << "\" height=\"" << plot_h
    << "\" fill=\"none\" stroke=\"#888\"/>\n";
  for (double t = t_lo; t <= t_hi * 1.0001; t *= 10) {
    s << "<line x1=\"" << xpos(t) << "\" x2=\"" << xpos(t) << "\" y1=\"" << top << "\" y2=\"" << top + plot_h
      << "\" stroke=\"#eee\"/>\n<text x=\"" << xpos(t) << "\" y=\"" << top + plot_h + 14 << "\" text-anchor=\"middle\">"
      << fmt(t) << "</text>\n";
  }
  const double step = y_max - 1.0 > 0.2 ? 0.1 : 0.02;
  for (double r = 1.0; r <= y_max + 1e-9; r += step) {
    s << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << ypos(r) << "\" y2=\"" << ypos(r)
      << "\" stroke=\"" << (std::abs(r - 1.0) < 1e-9 ? "#888" : "#eee") << "\"/>\n<text x=\"" << left - 4 << "\" y=\""
      << ypos(r) + 4 << "\" text-anchor=\"end\">" << fmt(r, "%.2f") << "</text>\n";
  }
  if (y_max > 1.02) {
    s << "<line x1=\"" << left << "\" x2=\"" << left + plot_w << "\" y1=\"" << ypos(1.02) << "\" y2=\"" << ypos(1.02)
      << "\" stroke=\"#888\" stroke-dasharray=\"4,3\"/>\n<text x=\"" << left + plot_w - 2 << "\" y=\"" << ypos(1.02) - 3
      << "\" text-anchor=\"end\" fill=\"#666\">1.02</text>\n";
  }
  s << "<text x=\"" << left + plot_w / 2 << "\" y=\"" << top + plot_h + 32 << "\" text-anchor=\"middle\">time to the "
       "path reported (the first solution; OMPL's final one), ms</text>\n";
  for (size_t k = 0; k < series.size(); ++k) {
    const auto& [planner, pts] = series[k];
    const std::string colour = kColours[k % kColourCount];
    std::vector<double> ts, rs;
    for (const Point& q : pts) {
      ts.push_back(q.t), rs.push_back(q.ratio);
      if (q.ratio > y_max) {
        const double x = xpos(q.t), y = ypos(y_max);
        s << "<path d=\"M" << x - 3 << "," << y + 5 << " L" << x + 3 << "," << y + 5 << " L" << x << "," << y - 1
          << " Z\" fill=\"" << colour << "\" fill-opacity=\"0.7\"/>\n";
      } else {
        s << "<circle cx=\"" << xpos(q.t) << "\" cy=\"" << ypos(q.ratio) << "\" r=\"2.5\" fill=\"" << colour
          << "\" fill-opacity=\"0.6\"/>\n";
      }
    }
    const double ly = top + 16.0 * static_cast<double>(k);
    s << "<circle cx=\"" << left + plot_w + 20 << "\" cy=\"" << ly << "\" r=\"4\" fill=\"" << colour << "\"/>\n<text x=\""
      << left + plot_w + 30 << "\" y=\"" << ly + 4 << "\">" << escape(planner) << " (" << pts.size() << ")</text>\n";
    if (pts.empty()) continue;
    const double x = xpos(median(ts)), y = ypos(std::min(median(rs), y_max));
    s << "<path d=\"M" << x - 6 << "," << y << " L" << x + 6 << "," << y << " M" << x << "," << y - 6 << " L" << x << ","
      << y + 6 << "\" stroke=\"" << colour << "\" stroke-width=\"2.5\"/>\n";
  }
  s << "</svg>\n";
  return s.str();
}

// ---- the targets of the comparison ----

std::string targets(const Data& d) {
  std::ostringstream s;
  const auto ompl_ids = [&](const std::string& algorithm) {
    std::vector<std::string> v;
    for (const auto& p : d.planners) {
      if (is_ompl(d, p) && (algorithm.empty() || (d.algorithm_of.count(p) && d.algorithm_of.at(p) == algorithm))) {
        v.push_back(p);
      }
    }
    return v;
  };
  const std::string mvn = std::find(d.planners.begin(), d.planners.end(), "mvn") != d.planners.end() ? "mvn" : "";
  if (mvn.empty()) return "No planner with id `mvn` in these results.\n";
  s << "Medians per map over successful runs; \"best\" is the shortest valid path any planner found for the\n"
       "query; \"within 1.05x\" is never when most runs never got there; rotations and cusps are compared on\n"
       "the queries both mvn and some OMPL run solved (mvn's median / the median of those OMPL runs).\n\n";
  s << "| map | mvn first ms | fastest RRTConnect first ms | mvn within 1.05x ms | fastest OMPL within 1.05x ms (who) | "
       "ratio | mvn cold ms | RRT* within 1.05x ms (who) | success mvn / any | rotations mvn / OMPL | cusps mvn / OMPL |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& map : d.maps) {
    const Row m = summarise(d, map, mvn);
    double rrtc = kInf;
    for (const auto& p : ompl_ids("RRTConnect")) rrtc = std::min(rrtc, summarise(d, map, p).first_ms);
    double fastest = kInf, rrtstar = kInf;
    std::string who, who_star;
    for (const auto& p : ompl_ids("")) {
      const double t = summarise(d, map, p).t105_ms;
      if (t < fastest) fastest = t, who = p;
    }
    for (const auto& p : ompl_ids("RRTstar")) {
      const double t = summarise(d, map, p).t105_ms;
      if (t < rrtstar) rrtstar = t, who_star = p;
    }
    // Success wherever any planner succeeds (per query).
    int any = 0, mvn_ok = 0;
    for (int q = 0; q < queries_of(d, map); ++q) {
      bool some = false, ours = false;
      for (const auto& r : d.records) {
        if (r.map != map || r.query != q || r.reference || !r.success) continue;
        some = true;
        ours = ours || r.planner == mvn;
      }
      any += some;
      mvn_ok += ours;
    }
    // Rotations and cusps paired by query: OMPL's successful runs on the queries mvn solved, and
    // mvn's paths on the queries some OMPL run solved.
    std::vector<double> orot, ocusp, mrot, mcusp;
    for (const auto* mr : runs_of(d, map, mvn)) {
      if (!mr->success) continue;
      bool paired = false;
      for (const auto& p : ompl_ids("")) {
        for (const auto* r : runs_of(d, map, p)) {
          if (r->success && r->query == mr->query) orot.push_back(r->rotations), ocusp.push_back(r->cusps), paired = true;
        }
      }
      if (paired) mrot.push_back(mr->rotations), mcusp.push_back(mr->cusps);
    }
    s << "| " << map << " | " << fmt(m.first_ms) << " | " << fmt(rrtc) << " | " << fmt(m.t105_ms) << " | "
      << fmt(fastest) << (who.empty() ? "" : " (" + who + ")") << " | "
      << (std::isfinite(m.t105_ms) && std::isfinite(fastest) && fastest > 0 ? fmt(m.t105_ms / fastest) : "-") << " | "
      << fmt(m.cold_ms) << " | " << fmt(rrtstar) << (who_star.empty() ? "" : " (" + who_star + ")") << " | " << mvn_ok
      << " / " << any << " | " << fmt(median(mrot), "%.0f") << " / " << fmt(median(orot), "%.0f") << " | "
      << fmt(median(mcusp), "%.0f") << " / " << fmt(median(ocusp), "%.1f") << " |\n";
  }
  // Where OMPL fails: queries on which no OMPL run succeeded, or some failed.
  s << "\nOMPL failures and MVN on the same queries (all OMPL runs of the map):\n\n";
  s << "| map | OMPL runs | failed or timed out | crashed | queries no OMPL run solved | of them solved by mvn | "
       "mvn median ms there |\n|---|---|---|---|---|---|---|\n";
  for (const auto& map : d.maps) {
    int runs = 0, failed = 0, crashed = 0, unsolved = 0, mvn_solved = 0;
    std::vector<double> mvn_ms;
    for (int q = 0; q < queries_of(d, map); ++q) {
      bool some = false;
      for (const auto& r : d.records) {
        if (r.map != map || r.query != q || !is_ompl(d, r.planner)) continue;
        ++runs;
        failed += !r.success;
        crashed += r.status == "crashed";
        some = some || r.success;
      }
      if (some) continue;
      ++unsolved;
      for (const auto& r : d.records) {
        if (r.map == map && r.query == q && r.planner == mvn && r.success) ++mvn_solved, mvn_ms.push_back(r.time_first_s * 1000);
      }
    }
    s << "| " << map << " | " << runs << " | " << failed << " | " << crashed << " | " << unsolved << " | " << mvn_solved
      << " | " << fmt(median(mvn_ms)) << " |\n";
  }
  return s.str();
}

// ---- the robust planner (paper section 8.3): its claim against the harness's Monte Carlo ----

const RunRecord* record_of(const Data& d, const std::string& planner, const std::string& map, int query) {
  for (const auto& r : d.records) {
    if (r.planner == planner && r.map == map && r.query == query) return &r;
  }
  return nullptr;
}

std::string robust_section(const Data& d) {
  std::vector<std::string> robust_ids;
  for (const auto& p : d.planners) {
    if (d.kind_of.at(p) == "mvn-robust") robust_ids.push_back(p);
  }
  if (robust_ids.empty()) return "";
  const bool have_mvn = std::find(d.planners.begin(), d.planners.end(), "mvn") != d.planners.end();
  std::ostringstream s;
  // The certificate's seeds (robust/src/planner.cpp: seed + 7919 k per look, a fresh confirmation
  // at seed + 1000003 + 7919 k): a suite Monte Carlo seed among them replays certificate runs.
  for (const auto& p : d.meta.planners) {
    if (p.at("kind") != "mvn-robust") continue;
    uint64_t seed = 1;
    for (const auto& kv : p.at("settings")) {
      if (kv[0] == "seed") seed = static_cast<uint64_t>(std::stod(kv[1].get<std::string>()));
    }
    for (uint64_t k = 0; k < 5; ++k) {
      if (d.meta.mc_seed == seed + 7919 * k || d.meta.mc_seed == seed + 1000003 + 7919 * k) {
        s << "**Warning**: the Monte Carlo seed " << d.meta.mc_seed << " is one of " << p.at("id").get<std::string>()
          << "'s certificate seeds, so its measured rates replay certificate runs and are not independent of "
             "its claim.\n\n";
        k = 5;
      }
    }
  }
  s << "Per robust run: its query time against the plain `mvn` run of the same query (the target: within\n"
       "3x), the probability it claims (certified by its own Monte Carlo, fixed seed) against the harness's\n"
       "Monte Carlo (the suite's runs and seed, relocalising where the path says: `relocalize`), the best\n"
       "Monte Carlo rate of the other planners on the query, and what it added to the plain path.\n\n";
  s << "| planner | map | query | status | robust ms | mvn ms | ratio | claimed p | certified | certificate | "
       "Monte Carlo (95 % interval) | mvn Monte Carlo | best other Monte Carlo (who) | relocalisations added | "
       "intermediate points | waypoints added | length / mvn length |\n";
  s << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& id : robust_ids) {
    for (const auto& r : d.records) {
      if (r.planner != id) continue;
      const RunRecord* plain = have_mvn ? record_of(d, "mvn", r.map, r.query) : nullptr;
      const bool plain_ok = plain && plain->success;
      double best_mc = kNaN;
      std::string who;
      for (const auto& o : d.records) {
        if (o.map != r.map || o.query != r.query || o.planner == id || o.reference || !o.success) continue;
        if (!std::isfinite(o.mc_rate)) continue;
        if (std::isnan(best_mc) || o.mc_rate > best_mc) best_mc = o.mc_rate, who = o.planner;
      }
      const double ms = r.time_total_s * 1000;
      s << "| " << id << " | " << r.map << " | " << r.query << " | " << r.status << " | " << fmt(ms) << " | "
        << (plain_ok ? fmt(plain->time_total_s * 1000) : "-") << " | "
        << (plain_ok && r.success ? fmt(ms / (plain->time_total_s * 1000), "%.1fx") : "-") << " | "
        << (r.robust ? fmt(r.claimed_probability, "%.3f") : "-") << " | "
        << (r.robust ? (r.certified ? "yes" : "no") : "-") << " | "
        << (r.robust && r.certificate_runs > 0
                ? std::to_string(r.certificate_successes) + "/" + std::to_string(r.certificate_runs)
                : "-")
        << " | "
        << (r.mc_runs > 0 ? fmt(r.mc_rate, "%.2f") + " [" + fmt(r.mc_lo, "%.2f") + ", " + fmt(r.mc_hi, "%.2f") + "]"
                          : "-")
        << " | " << (plain_ok ? fmt(plain->mc_rate, "%.2f") : "-") << " | "
        << (who.empty() ? "-" : fmt(best_mc, "%.2f") + " (" + who + ")") << " | "
        << (r.robust && r.success ? std::to_string(r.relocalisations_added) : "-") << " | "
        << (r.robust && r.success ? std::to_string(r.intermediate_points) : "-") << " | "
        << (r.robust && r.success ? std::to_string(r.waypoints_added) : "-") << " | "
        << (plain_ok && r.success ? fmt(r.length_m / plain->length_m, "%.3f") : "-") << " |\n";
    }
  }
  // Per map: medians, and how often the measured rate is compatible with the claim.
  s << "\nPer map (medians over the solved robust runs; \"claim holds\": the harness's 95 % interval reaches\n"
       "the claim, i.e. the Monte Carlo does not refute it; \"confirmed\": its lower end reaches the claim):\n\n"
       "| planner | map | solved | certified | ratio to mvn | claimed p | Monte Carlo | mvn Monte "
       "Carlo | claim holds | confirmed | relocalisations added | waypoints added | length / mvn |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& id : robust_ids) {
    for (const auto& map : d.maps) {
      int total = 0, solved = 0, certified = 0, holds = 0, confirmed = 0;
      std::vector<double> ratio, claim, mc, plain_mc, reloc, added, length;
      for (const auto* r : runs_of(d, map, id)) {
        ++total;
        if (!r->success) continue;
        ++solved;
        certified += r->certified;
        claim.push_back(r->claimed_probability);
        mc.push_back(r->mc_rate);
        holds += r->mc_runs > 0 && r->mc_hi >= r->claimed_probability;
        confirmed += r->mc_runs > 0 && r->claimed_probability > 0 && r->mc_lo >= r->claimed_probability;
        reloc.push_back(r->relocalisations_added);
        added.push_back(r->waypoints_added);
        const RunRecord* plain = have_mvn ? record_of(d, "mvn", r->map, r->query) : nullptr;
        if (plain && plain->success) {
          ratio.push_back(r->time_total_s / plain->time_total_s);
          plain_mc.push_back(plain->mc_rate);
          length.push_back(r->length_m / plain->length_m);
        }
      }
      if (total == 0) continue;
      s << "| " << id << " | " << map << " | " << solved << "/" << total << " | " << certified << " | "
        << fmt(median(ratio), "%.1fx") << " | " << fmt(median(claim), "%.3f") << " | " << fmt(median(mc), "%.2f")
        << " | " << fmt(median(plain_mc), "%.2f") << " | " << holds << "/" << solved << " | " << confirmed << "/"
        << solved << " | "
        << fmt(median(reloc), "%.0f") << " | " << fmt(median(added), "%.0f") << " | " << fmt(median(length), "%.3f")
        << " |\n";
    }
  }
  return s.str();
}

std::string header(const Data& d, const ReportOptions& o) {
  std::ostringstream s;
  const auto& m = d.meta;
  s << "Suite `" << m.suite_name << "`, " << m.date << ", host `" << m.hostname << "` (" << m.cpu << "), " << m.jobs
    << " worker processes; " << m.tasks << " runs in " << fmt(m.total_s, "%.0f") << " s"
    << (m.shards.size() > 1 ? " (summed over " + std::to_string(m.shards.size()) + " shards)" : "") << ". Time limit "
    << m.time_limit_s << " s per run, " << m.runs << " runs (seeds " << m.seed << " to " << m.seed + m.runs - 1
    << ") of every randomised planner, one of the deterministic ones (mvn, mvn-holonomic, mvn-robust, the bound); Monte Carlo "
    << m.mc_runs << " executions per valid path (seed " << m.mc_seed << ", the robot's odometry noise).\n";
  if (!o.command.empty()) s << "\nReproduce: `" << o.command << "`.\n";
  return s.str();
}

/// "yes" only when a reference (bound) planner ran on the map and its bound applies there.
std::string bound_proven(const Data& d, const std::string& map, bool applies) {
  bool ran = false;
  for (const auto& r : d.records) ran = ran || (r.map == map && r.reference && r.success);
  if (!ran) return "no bound planner ran";
  return applies ? "yes" : "no";
}

std::string maps_table(const Data& d) {
  std::ostringstream s;
  s << "| map | file | robot | grid side | m/cell | sectors | queries | world build ms | MVN model + cache ms | "
       "lower bound proven |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : d.meta.maps) {
    const std::string name = m.at("name").get<std::string>();
    double model = kNaN;
    for (const auto& r : d.records) {
      if (r.map == name && r.model_ms > 0) model = std::isnan(model) ? r.model_ms : std::max(model, r.model_ms);
    }
    s << "| " << name << " | `" << fs::path(m.at("file").get<std::string>()).filename().string() << "` | "
      << m.at("robot").get<std::string>() << " | " << m.at("side") << " | " << m.at("resolution") << " | "
      << m.at("angles") << " | " << m.at("queries").size() << " | " << fmt(m.at("world_ms").get<double>(), "%.0f")
      << " | " << fmt(model, "%.0f") << " | " << bound_proven(d, name, m.value("lower_bound_applies", false)) << " |\n";
  }
  return s.str();
}

void write_text(const fs::path& p, const std::string& text) { write_atomically(p, text); }

}  // namespace

std::optional<VerifySummary> write_report(const ReportOptions& o) {
  const Data d = load(o.results);
  std::error_code ec;
  fs::create_directories(o.out_dir, ec);
  if (ec) throw geometry::InputError(o.out_dir.string(), "folder", "cannot be created: " + ec.message());
  write_text(o.out_dir / "time_first.svg",
             plot(d, "Time to first solution", "ms", true, [](const RunRecord& r) { return r.time_first_s * 1000; }, true));
  write_text(o.out_dir / "length.svg", plot(d, "Path length / best length of the query", "ratio", false,
                                            [&](const RunRecord& r) {
                                              const auto it = d.best.find({r.map, r.query});
                                              return it == d.best.end() ? kNaN : r.length_m / it->second;
                                            },
                                            true));
  write_text(o.out_dir / "length_time.svg", length_time_plot(d));
  write_text(o.out_dir / "rotations.svg",
             plot(d, "Rotations (turns in place; arcs for the curve spaces)", "count", false,
                  [](const RunRecord& r) { return static_cast<double>(r.rotations); }, true));
  write_text(o.out_dir / "mc_success.svg",
             plot(d, "Monte Carlo collision-free rate", "share", false, [](const RunRecord& r) { return r.mc_rate; }, true));

  std::ostringstream md;
  md << "# Planner comparison: results\n\n"
        "Generated by `mvnplan bench-report` from the results of `mvnplan bench` (docs/bench.md explains the\n"
        "metrics); do not edit by hand. Results folder: `" << o.results.string() << "` (runs.jsonl, meta.json,\n"
        "results.csv, results.db in OMPL's benchmark-database layout; `mvnplan bench-merge FOLDER --out X` writes\n"
        "the OMPL benchmark logs again).\n\n";
  md << header(d, o) << "\n";
  md << "## Maps\n\n" << maps_table(d) << "\n";
  md << "## Plots\n\n![time to first solution](time_first.svg)\n\n![length](length.svg)\n\n"
        "![length against time](length_time.svg)\n\n"
        "![rotations](rotations.svg)\n\n![Monte Carlo success](mc_success.svg)\n\n";
  md << "## Against the targets\n\n" << targets(d) << "\n";
  if (const std::string rs = robust_section(d); !rs.empty()) md << "## The robust planner\n\n" << rs << "\n";
  md << "## Per map\n\nMedians over successful runs (times, lengths, counts, clearance, Monte Carlo), over all runs\n"
        "(memory). \"success\": reached the goal with a path the exact check accepts. The bound row is the grid\n"
        "lower bound (not a path; its ratio is bound / best).\n\n";
  for (const auto& map : d.maps) md << "### " << map << "\n\n" << summary_table(d, map) << "\n";
  md << "## Per query\n\n| map | query | label | best length m | lower bound m | solved by |\n|---|---|---|---|---|---|\n";
  for (const auto& mm : d.meta.maps) {
    const std::string map = mm.at("name").get<std::string>();
    for (size_t q = 0; q < mm.at("queries").size(); ++q) {
      std::set<std::string> solved;
      for (const auto& r : d.records) {
        if (r.map == map && r.query == static_cast<int>(q) && r.success && !r.reference) solved.insert(r.planner);
      }
      std::string who;
      for (const auto& p : d.planners) {
        if (!solved.count(p)) continue;
        // The planner's first successful run of the query, linked to its path file.
        std::string link;
        for (const auto& r : d.records) {
          if (r.map == map && r.query == static_cast<int>(q) && r.planner == p && r.success && link.empty()) {
            const std::string file = path_file_name(r);
            if (!file.empty()) link = fs::relative(o.results / file, o.out_dir).generic_string();
          }
        }
        who += (who.empty() ? "" : ", ") + (link.empty() ? p : "[" + p + "](" + link + ")");
      }
      const auto b = d.best.find({map, static_cast<int>(q)});
      const auto lb = d.bound.find({map, static_cast<int>(q)});
      md << "| " << map << " | " << q << " | " << mm.at("queries")[q].at("label").get<std::string>() << " | "
         << (b == d.best.end() ? "-" : fmt(b->second, "%.2f")) << " | "
         << (lb == d.bound.end() ? "-" : fmt(lb->second, "%.2f")) << " | " << (who.empty() ? "none" : who) << " |\n";
    }
  }
  md << "\n## Paths\n\nEvery run's path is kept in the results folder under `paths/MAP/PLANNER/qQUERY-rRUN.json` "
        "(mvnplan-path/1, the file `mvnplan plan` writes; curve planners' paths as mvnplan-curve/1, densely "
        "sampled); the planners in the table above link their first successful run. Any checker can read them, "
        "for example `tools/check_path.py --map MAP --robot ROBOT --path FILE` (docs/checker.md).\n\n";
  std::optional<VerifySummary> verified;
  if (o.verify) {
    verified = verify_results({.results = o.results, .checker = o.checker, .mc_runs = 0});
    md << "### The independent check\n\n" << verify_markdown(*verified, o.checker.filename().string()) << "\n";
  }
  write_text(o.out_dir / "README.md", md.str());

  if (o.performance_md.empty()) return verified;
  const std::string begin = "<!-- mvnplan bench-report: begin -->", end = "<!-- mvnplan bench-report: end -->";
  std::string text;
  {
    std::ifstream in(o.performance_md);
    if (!in) throw geometry::InputError(o.performance_md.string(), "file", "cannot be read");
    std::stringstream buf;
    buf << in.rdbuf();
    text = buf.str();
  }
  std::ostringstream section;
  section << begin << "\n\n(Generated by `mvnplan bench-report`; details and plots in docs/results/README.md.)\n\n"
          << header(d, o) << "\n" << maps_table(d) << "\n### Against the targets\n\n" << targets(d) << "\n";
  if (const std::string rs = robust_section(d); !rs.empty()) section << "### The robust planner\n\n" << rs << "\n";
  for (const auto& map : d.maps) section << "### " << map << "\n\n" << summary_table(d, map) << "\n";
  section << end;
  const auto a = text.find(begin), b = text.find(end);
  if (a != std::string::npos && b != std::string::npos && b > a) {
    text = text.substr(0, a) + section.str() + text.substr(b + end.size());
  } else {
    text += "\n## Planner comparison (`mvnplan bench`)\n\n" + section.str() + "\n";
  }
  write_text(o.performance_md, text);
  return verified;
}

}  // namespace mvnplan::harness
