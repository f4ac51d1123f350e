#include "rail_planner/io/svg_document.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

namespace rail_planner::io {

SvgDocument::SvgDocument(double width, double height) : width_(width), height_(height) {}

std::string SvgDocument::num(double value) {
  if (!std::isfinite(value)) return "0";
  char buffer[32];
  std::snprintf(buffer, sizeof(buffer), "%.2f", value);
  std::string text(buffer);
  while (!text.empty() && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  if (text == "-0") text = "0";
  return text;
}

std::string SvgDocument::escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

void SvgDocument::line(double x1, double y1, double x2, double y2, const std::string& stroke,
                       double width, const std::string& extra) {
  body_ << "<line x1=\"" << num(x1) << "\" y1=\"" << num(y1) << "\" x2=\"" << num(x2)
        << "\" y2=\"" << num(y2) << "\" stroke=\"" << escape(stroke) << "\" stroke-width=\""
        << num(width) << "\" " << extra << "/>\n";
}

void SvgDocument::polyline(const std::string& points, const std::string& stroke, double width,
                           const std::string& extra) {
  body_ << "<polyline points=\"" << points << "\" fill=\"none\" stroke=\"" << escape(stroke)
        << "\" stroke-width=\"" << num(width)
        << "\" stroke-linejoin=\"round\" stroke-linecap=\"round\" " << extra << "/>\n";
}

void SvgDocument::polygon(const std::string& points, const std::string& fill,
                          const std::string& stroke, double width) {
  body_ << "<polygon points=\"" << points << "\" fill=\"" << escape(fill) << "\" stroke=\""
        << escape(stroke) << "\" stroke-width=\"" << num(width) << "\"/>\n";
}

void SvgDocument::rect(double x, double y, double w, double h, const std::string& fill,
                       const std::string& stroke, double width, const std::string& extra) {
  body_ << "<rect x=\"" << num(x) << "\" y=\"" << num(y) << "\" width=\"" << num(w)
        << "\" height=\"" << num(h) << "\" fill=\"" << escape(fill) << "\" stroke=\""
        << escape(stroke) << "\" stroke-width=\"" << num(width) << "\" " << extra << "/>\n";
}

void SvgDocument::circle(double cx, double cy, double r, const std::string& fill,
                         const std::string& stroke, double width) {
  body_ << "<circle cx=\"" << num(cx) << "\" cy=\"" << num(cy) << "\" r=\"" << num(r)
        << "\" fill=\"" << escape(fill) << "\" stroke=\"" << escape(stroke)
        << "\" stroke-width=\"" << num(width) << "\"/>\n";
}

void SvgDocument::text(double x, double y, const std::string& content, double size,
                       const std::string& anchor, const std::string& fill,
                       const std::string& extra) {
  body_ << "<text x=\"" << num(x) << "\" y=\"" << num(y) << "\" font-size=\"" << num(size)
        << "\" text-anchor=\"" << escape(anchor) << "\" fill=\"" << escape(fill)
        << "\" font-family=\"DejaVu Sans, Arial, sans-serif\" " << extra << ">"
        << escape(content) << "</text>\n";
}

void SvgDocument::raw(const std::string& markup) { body_ << markup << '\n'; }

std::string SvgDocument::str() const {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << num(width_) << "\" height=\""
      << num(height_) << "\" viewBox=\"0 0 " << num(width_) << ' ' << num(height_) << "\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << body_.str() << "</svg>\n";
  return out.str();
}

void SvgDocument::save(const std::string& path) const {
  std::ofstream file(path);
  if (!file) throw std::runtime_error("cannot write " + path);
  file << str();
  if (!file) throw std::runtime_error("cannot write " + path);
}

const char* seriesColour(std::size_t i) {
  // Blue, red, green first: the paper's Figure 9 order of priority.
  static const char* const kPalette[] = {"#1f5fbf", "#d62728", "#2ca02c", "#ff7f0e",
                                         "#9467bd", "#8c564b", "#e377c2", "#17becf",
                                         "#7f7f7f", "#bcbd22", "#393b79", "#843c39"};
  return kPalette[i % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

}  // namespace rail_planner::io
