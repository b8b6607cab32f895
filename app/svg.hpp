// A small SVG writer in world coordinates (metres, y up): the picture of a map, codes,
// paths and, later, uncertainty ellipses.
#pragma once

#include <string>
#include <vector>

#include "mvnplan/geometry/types.hpp"

namespace mvnplan::app {

class Svg {
 public:
  /// A drawing of the world rectangle `view`, `pixels_wide` pixels across.
  Svg(const geometry::Bounds& view, double pixels_wide = 1000.0);

  void rect(double x0, double y0, double x1, double y1, const std::string& style);
  void polygon(const std::vector<geometry::Vec2>& points, const std::string& style);
  void polyline(const std::vector<geometry::Vec2>& points, const std::string& style);
  void line(geometry::Vec2 a, geometry::Vec2 b, const std::string& style);
  void circle(geometry::Vec2 centre, double radius_px, const std::string& style);
  void text(geometry::Vec2 at, const std::string& text, const std::string& style = "font: 14px sans-serif");
  /// An arrow for a heading at a pose, `length` metres long.
  void heading(const geometry::Pose& pose, double length, const std::string& style);
  void begin_group(const std::string& id);
  void end_group();
  /// A caption line under the drawing.
  void caption(const std::string& text);
  /// A legend entry under the captions: a swatch drawn with `style` (a rectangle, or a line
  /// when `line` is set) and what it means.
  void legend(const std::string& style, const std::string& meaning, bool line = false);

  [[nodiscard]] std::string str() const;

 private:
  [[nodiscard]] double px(double x) const;
  [[nodiscard]] double py(double y) const;
  geometry::Bounds view_;
  double scale_;
  std::string body_;
  std::vector<std::string> captions_;
  struct LegendEntry {
    std::string style, meaning;
    bool line = false;
  };
  std::vector<LegendEntry> legend_;
};

std::string escape_xml(const std::string& s);

}  // namespace mvnplan::app
