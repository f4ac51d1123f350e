#pragma once

#include <sstream>
#include <string>

namespace rail_planner::io {

/**
 * A minimal SVG writer: a canvas in user units, elements appended as text.
 * Every picture the project draws (track maps, space–time diagrams, plots)
 * goes through it, so escaping and number formatting live in one place.
 */
class SvgDocument {
 public:
  /// @param width, height canvas size in pixels (viewBox the same)
  SvgDocument(double width, double height);

  void line(double x1, double y1, double x2, double y2, const std::string& stroke,
            double width = 1.0, const std::string& extra = "");
  void polyline(const std::string& points, const std::string& stroke, double width = 1.0,
                const std::string& extra = "");
  void polygon(const std::string& points, const std::string& fill,
               const std::string& stroke = "none", double width = 1.0);
  void rect(double x, double y, double w, double h, const std::string& fill,
            const std::string& stroke = "none", double width = 1.0, const std::string& extra = "");
  void circle(double cx, double cy, double r, const std::string& fill,
              const std::string& stroke = "none", double width = 1.0);
  /// anchor: "start", "middle" or "end"
  void text(double x, double y, const std::string& content, double size = 10.0,
            const std::string& anchor = "start", const std::string& fill = "#222",
            const std::string& extra = "");
  /// Raw markup (already escaped), e.g. a <g> with a transform.
  void raw(const std::string& markup);

  /// The whole document.
  std::string str() const;
  /// Writes str() to a file. @throw std::runtime_error when it cannot be written
  void save(const std::string& path) const;

  /// XML-escapes text content and attribute values.
  static std::string escape(const std::string& text);
  /// A compact number: at most 2 decimals, no trailing zeros.
  static std::string num(double value);

 private:
  double width_;
  double height_;
  std::ostringstream body_;
};

/// The i-th colour of a palette that stays distinguishable for ~12 series.
const char* seriesColour(std::size_t i);

}  // namespace rail_planner::io
