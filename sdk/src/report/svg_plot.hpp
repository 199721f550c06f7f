// A small SVG plot: axes with ticks, lines, stacked areas, markers and segments, rendered as one
// inline <svg> element (no scripts, no external resources). The margins grow to fit the tick
// labels, and labels that would still not fit are squeezed (textLength), so that no text is cut off
// at the edges. Private to the report library.
#pragma once

#include <string>
#include <vector>

namespace segue::report {

struct Stroke {
   std::string color = "#1f77b4";
   double      width = 1.5;
   std::string dash; // SVG stroke-dasharray, empty for solid
   double      opacity = 1.0;
};

class SvgPlot {
 public:
   // `kind` tags the <svg> (data-plot attribute) so tests and readers can tell the plots apart;
   // `id` is unique within the page (it names the clip path).
   SvgPlot(std::string kind, std::string id, double width, double height);

   void set_title(std::string title) { title_ = std::move(title); }
   void set_labels(std::string x, std::string y);
   // Fixed ranges; unset ones follow the data (padded by 4 %).
   void set_x_range(double lo, double hi);
   void set_y_range(double lo, double hi);
   // One data unit is as long on both axes (x–y paths, arm snapshots).
   void set_equal_aspect() { equal_aspect_ = true; }

   void line(const std::vector<double> &x, const std::vector<double> &y, const Stroke &stroke);
   // The band between `lower` and `upper`, filled.
   void band(const std::vector<double> &x,
             const std::vector<double> &lower,
             const std::vector<double> &upper,
             const std::string         &color,
             double                     opacity = 0.85);
   void horizontal(double y, const Stroke &stroke);
   void segment(double x0, double y0, double x1, double y1, const Stroke &stroke);
   void marker(double             x,
               double             y,
               const std::string &color,
               const std::string &label = {},
               double             radius = 3.5);

   std::string render() const;
   double      width() const { return width_; }

 private:
   struct Item {
      enum class Kind { line, band, horizontal, segment, marker } kind;
      std::vector<double> x, y, y2;
      Stroke              stroke;
      std::string         fill;
      std::string         label;
      double              value = 0.0; // horizontal: y; marker: radius
   };
   void extend(double x, double y);

   std::string       kind_, id_;
   double            width_, height_;
   std::string       title_, x_label_, y_label_;
   bool              x_fixed_ = false, y_fixed_ = false, equal_aspect_ = false;
   double            x_lo_ = 0, x_hi_ = 0, y_lo_ = 0, y_hi_ = 0;
   double            data_x_lo_ = 0, data_x_hi_ = 0, data_y_lo_ = 0, data_y_hi_ = 0;
   bool              has_data_ = false;
   std::vector<Item> items_;
};

// Escapes &, <, >, " for HTML text and attributes.
std::string escape_html(const std::string &text);

// An upper estimate of the width [px] of `text` (UTF-8) drawn in the report's sans-serif at
// `font_px`, with which the plots make room for their labels.
double text_width(const std::string &text, double font_px, bool bold = false);

} // namespace segue::report
