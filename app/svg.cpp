#include "svg.hpp"

#include <cmath>
#include <cstdio>

namespace mvnplan::app {
namespace {

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

}  // namespace

std::string escape_xml(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

Svg::Svg(const geometry::Bounds& view, double pixels_wide)
    : view_(view), scale_(pixels_wide / std::max(view.width(), 1e-9)) {}

double Svg::px(double x) const { return (x - view_.xmin) * scale_; }
double Svg::py(double y) const { return (view_.ymax - y) * scale_; }

void Svg::rect(double x0, double y0, double x1, double y1, const std::string& style) {
  body_ += "<rect x=\"" + num(px(x0)) + "\" y=\"" + num(py(y1)) + "\" width=\"" + num((x1 - x0) * scale_) +
           "\" height=\"" + num((y1 - y0) * scale_) + "\" style=\"" + style + "\"/>\n";
}

void Svg::polygon(const std::vector<geometry::Vec2>& points, const std::string& style) {
  body_ += "<polygon points=\"";
  for (const auto& p : points) body_ += num(px(p.x)) + "," + num(py(p.y)) + " ";
  body_ += "\" style=\"" + style + "\"/>\n";
}

void Svg::polyline(const std::vector<geometry::Vec2>& points, const std::string& style) {
  body_ += "<polyline points=\"";
  for (const auto& p : points) body_ += num(px(p.x)) + "," + num(py(p.y)) + " ";
  body_ += "\" style=\"fill:none;" + style + "\"/>\n";
}

void Svg::line(geometry::Vec2 a, geometry::Vec2 b, const std::string& style) {
  body_ += "<line x1=\"" + num(px(a.x)) + "\" y1=\"" + num(py(a.y)) + "\" x2=\"" + num(px(b.x)) + "\" y2=\"" +
           num(py(b.y)) + "\" style=\"" + style + "\"/>\n";
}

void Svg::circle(geometry::Vec2 centre, double radius_px, const std::string& style) {
  body_ += "<circle cx=\"" + num(px(centre.x)) + "\" cy=\"" + num(py(centre.y)) + "\" r=\"" + num(radius_px) +
           "\" style=\"" + style + "\"/>\n";
}

void Svg::text(geometry::Vec2 at, const std::string& text, const std::string& style) {
  body_ += "<text x=\"" + num(px(at.x)) + "\" y=\"" + num(py(at.y)) + "\" style=\"" + style + "\">" +
           escape_xml(text) + "</text>\n";
}

void Svg::heading(const geometry::Pose& pose, double length, const std::string& style) {
  const geometry::Vec2 tip{pose.x + length * std::cos(pose.theta), pose.y + length * std::sin(pose.theta)};
  line({pose.x, pose.y}, tip, style);
  const double head = 0.35 * length;
  for (double side : {2.6, -2.6}) {
    line(tip, {tip.x + head * std::cos(pose.theta + side), tip.y + head * std::sin(pose.theta + side)}, style);
  }
}

void Svg::begin_group(const std::string& id) { body_ += "<g id=\"" + escape_xml(id) + "\">\n"; }
void Svg::end_group() { body_ += "</g>\n"; }
void Svg::caption(const std::string& text) { captions_.push_back(text); }
void Svg::legend(const std::string& style, const std::string& meaning, bool line) {
  legend_.push_back({style, meaning, line});
}

std::string Svg::str() const {
  const double w = view_.width() * scale_, h = view_.height() * scale_;
  const double lines = static_cast<double>(captions_.size() + legend_.size());
  const double extra = 22.0 * lines + (lines == 0 ? 0 : 10);
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" +
                    num(w) + "\" height=\"" + num(h + extra) + "\" viewBox=\"0 0 " + num(w) + " " + num(h + extra) +
                    "\">\n<rect width=\"100%\" height=\"100%\" style=\"fill:white\"/>\n";
  out += body_;
  double y = h + 22;
  for (const auto& c : captions_) {
    out += "<text x=\"8\" y=\"" + num(y) + "\" style=\"font: 15px sans-serif\">" + escape_xml(c) + "</text>\n";
    y += 22;
  }
  for (const auto& e : legend_) {
    if (e.line) {
      out += "<line x1=\"10\" y1=\"" + num(y - 5) + "\" x2=\"34\" y2=\"" + num(y - 5) + "\" style=\"" + e.style + "\"/>\n";
    } else {
      out += "<rect x=\"10\" y=\"" + num(y - 14) + "\" width=\"24\" height=\"14\" style=\"" + e.style + "\"/>\n";
    }
    out += "<text x=\"42\" y=\"" + num(y) + "\" style=\"font: 14px sans-serif\">" + escape_xml(e.meaning) + "</text>\n";
    y += 22;
  }
  return out + "</svg>\n";
}

}  // namespace mvnplan::app
