#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstring>

namespace segue::report {
namespace {

// The smallest margins; each grows to fit its labels (SvgPlot::render()).
constexpr double min_margin_left = 58, min_margin_right = 14, margin_top = 28, margin_bottom = 40;
constexpr double tick_font = 11, title_font = 13, label_font = 10, axis_font = 11;

// Tick positions at 1, 2 or 5 × 10^k covering [lo, hi] with about `target` ticks.
std::vector<double> nice_ticks(double lo, double hi, int target) {
   const double span = hi - lo;
   if (!(span > 0) || !std::isfinite(span))
      return {lo};
   const double raw = span / target;
   const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
   double       step = magnitude;
   for (double m : {1.0, 2.0, 5.0, 10.0})
      if (m * magnitude >= raw) {
         step = m * magnitude;
         break;
      }
   std::vector<double> ticks;
   for (double t = std::ceil(lo / step - 1e-9) * step; t <= hi + step * 1e-9; t += step)
      ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
   return ticks;
}

// The labels of a set of ticks: 4 significant digits, more when two neighbours would read the same
// (a nearly constant value on a fine scale).
std::vector<std::string> tick_labels(const std::vector<double> &ticks) {
   std::vector<std::string> labels;
   for (int digits = 4; digits <= 12; ++digits) {
      labels.clear();
      for (double t : ticks)
         labels.push_back(fmt::format("{:.{}g}", t, digits));
      bool distinct = true;
      for (std::size_t i = 1; i < labels.size(); ++i)
         distinct = distinct && labels[i] != labels[i - 1];
      if (distinct)
         break;
   }
   return labels;
}

double widest(const std::vector<double> &ticks) {
   double w = 0.0;
   for (const auto &label : tick_labels(ticks))
      w = std::max(w, text_width(label, tick_font));
   return w;
}

// Ticks whose labels, `gap` px apart at least, fit between neighbours `px_per_unit` apart.
std::vector<double>
fitting_ticks(double lo, double hi, int target, double px_per_unit, double gap) {
   std::vector<double> ticks = nice_ticks(lo, hi, target);
   for (int t = target - 1; t >= 2 && ticks.size() > 1; --t) {
      const double spacing = (ticks[1] - ticks[0]) * px_per_unit;
      if (widest(ticks) + gap <= spacing)
         break;
      ticks = nice_ticks(lo, hi, t);
   }
   return ticks;
}

// <text> attributes that squeeze it to `room` px when its estimated width exceeds it.
std::string fit_attributes(const std::string &text, double font, double room, bool bold = false) {
   if (text_width(text, font, bold) <= room)
      return {};
   return fmt::format(R"( textLength="{:.1f}" lengthAdjust="spacingAndGlyphs")", room);
}

} // namespace

std::string escape_html(const std::string &text) {
   std::string out;
   out.reserve(text.size());
   for (char c : text) {
      switch (c) {
      case '&':
         out += "&amp;";
         break;
      case '<':
         out += "&lt;";
         break;
      case '>':
         out += "&gt;";
         break;
      case '"':
         out += "&quot;";
         break;
      default:
         out += c;
      }
   }
   return out;
}

double text_width(const std::string &text, double font_px, bool bold) {
   // Advance widths in em, rounded up from DejaVu Sans (the sans-serif of Debian's browsers), by
   // class of character; non-ASCII code points count as wide letters.
   double em = 0.0;
   for (std::size_t i = 0; i < text.size(); ++i) {
      const auto c = static_cast<unsigned char>(text[i]);
      if (c >= 0x80) {
         if ((c & 0xC0) != 0x80) // the first byte of a UTF-8 sequence
            em += 0.9;
         continue;
      }
      if (std::strchr(" .,:;'|!ijl/", c))
         em += 0.36;
      else if (std::strchr("-()[]{}frt\"`", c))
         em += 0.44;
      else if (c == 'm' || c == 'W' || c == '%' || c == '@')
         em += 1.0;
      else if (c == 'w' || c == 'M' || c == '&')
         em += 0.9;
      else if (std::strchr("+=<>~#^*", c))
         em += 0.86;
      else if (c >= 'A' && c <= 'Z')
         em += 0.8;
      else
         em += 0.66; // digits, other lower-case letters, _ ? $
   }
   return em * font_px * (bold ? 1.12 : 1.0);
}

SvgPlot::SvgPlot(std::string kind, std::string id, double width, double height)
    : kind_(std::move(kind)), id_(std::move(id)), width_(width), height_(height) {}

void SvgPlot::set_labels(std::string x, std::string y) {
   x_label_ = std::move(x);
   y_label_ = std::move(y);
}

void SvgPlot::set_x_range(double lo, double hi) {
   x_fixed_ = true;
   x_lo_ = lo;
   x_hi_ = hi;
}

void SvgPlot::set_y_range(double lo, double hi) {
   y_fixed_ = true;
   y_lo_ = lo;
   y_hi_ = hi;
}

void SvgPlot::extend(double x, double y) {
   if (!std::isfinite(x) || !std::isfinite(y))
      return;
   if (!has_data_) {
      data_x_lo_ = data_x_hi_ = x;
      data_y_lo_ = data_y_hi_ = y;
      has_data_ = true;
      return;
   }
   data_x_lo_ = std::min(data_x_lo_, x);
   data_x_hi_ = std::max(data_x_hi_, x);
   data_y_lo_ = std::min(data_y_lo_, y);
   data_y_hi_ = std::max(data_y_hi_, y);
}

void SvgPlot::line(const std::vector<double> &x,
                   const std::vector<double> &y,
                   const Stroke              &stroke) {
   const std::size_t n = std::min(x.size(), y.size());
   for (std::size_t i = 0; i < n; ++i)
      extend(x[i], y[i]);
   items_.push_back({Item::Kind::line, x, y, {}, stroke, {}, {}, 0.0});
}

void SvgPlot::band(const std::vector<double> &x,
                   const std::vector<double> &lower,
                   const std::vector<double> &upper,
                   const std::string         &color,
                   double                     opacity) {
   for (std::size_t i = 0; i < x.size(); ++i) {
      extend(x[i], lower[i]);
      extend(x[i], upper[i]);
   }
   Stroke s;
   s.opacity = opacity;
   items_.push_back({Item::Kind::band, x, lower, upper, s, color, {}, 0.0});
}

void SvgPlot::horizontal(double y, const Stroke &stroke) {
   if (has_data_)
      extend(data_x_lo_, y);
   items_.push_back({Item::Kind::horizontal, {}, {}, {}, stroke, {}, {}, y});
}

void SvgPlot::segment(double x0, double y0, double x1, double y1, const Stroke &stroke) {
   extend(x0, y0);
   extend(x1, y1);
   items_.push_back({Item::Kind::segment, {x0, x1}, {y0, y1}, {}, stroke, {}, {}, 0.0});
}

void SvgPlot::marker(
    double x, double y, const std::string &color, const std::string &label, double radius) {
   extend(x, y);
   items_.push_back({Item::Kind::marker, {x}, {y}, {}, {}, color, label, radius});
}

std::string SvgPlot::render() const {
   double     x_lo = x_lo_, x_hi = x_hi_, y_lo = y_lo_, y_hi = y_hi_;
   const auto pad = [](double &lo, double &hi) {
      double span = hi - lo;
      if (!(span > 1e-12))
         span = std::max(1.0, std::abs(lo));
      lo -= 0.04 * span;
      hi += 0.04 * span;
   };
   if (!x_fixed_) {
      x_lo = has_data_ ? data_x_lo_ : 0.0;
      x_hi = has_data_ ? data_x_hi_ : 1.0;
      pad(x_lo, x_hi);
   }
   if (!y_fixed_) {
      y_lo = has_data_ ? data_y_lo_ : 0.0;
      y_hi = has_data_ ? data_y_hi_ : 1.0;
      pad(y_lo, y_hi);
   }
   const double plot_h = height_ - margin_top - margin_bottom;
   // The margins fit the tick labels: left, the widest y label and the rotated axis label beside
   // it; right, half the last x label (it is centred on its tick). An equal aspect widens the
   // ranges, which may change the labels: a few rounds, margins never shrinking, settle it.
   double              margin_left = min_margin_left, margin_right = min_margin_right;
   const double        x_lo0 = x_lo, x_hi0 = x_hi, y_lo0 = y_lo, y_hi0 = y_hi;
   std::vector<double> x_ticks, y_ticks;
   for (int round = 0;; ++round) {
      x_lo = x_lo0, x_hi = x_hi0, y_lo = y_lo0, y_hi = y_hi0;
      const double plot_w = width_ - margin_left - margin_right;
      if (equal_aspect_) {
         // Widen the tighter axis so that a data unit has one length in pixels.
         const double scale = std::max((x_hi - x_lo) / plot_w, (y_hi - y_lo) / plot_h);
         const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
         x_lo = cx - 0.5 * scale * plot_w;
         x_hi = cx + 0.5 * scale * plot_w;
         y_lo = cy - 0.5 * scale * plot_h;
         y_hi = cy + 0.5 * scale * plot_h;
      }
      y_ticks = fitting_ticks(y_lo, y_hi, 5, plot_h / (y_hi - y_lo), 2.0);
      x_ticks = fitting_ticks(x_lo, x_hi, 6, plot_w / (x_hi - x_lo), 10.0);
      const double left = std::ceil(26.0 + widest(y_ticks));
      double       right = min_margin_right;
      if (!x_ticks.empty()) {
         // the label of the last tick, centred on it, reaches this far past the frame
         const double last = margin_left + (x_ticks.back() - x_lo) / (x_hi - x_lo) * plot_w;
         const double half = 0.5 * text_width(tick_labels(x_ticks).back(), tick_font);
         right = std::max(min_margin_right, std::ceil(half + 3.0 - (margin_left + plot_w - last)));
      }
      if ((left <= margin_left && right <= margin_right) || round == 3)
         break; // the ranges and ticks are those of the final margins
      margin_left = std::max(margin_left, left);
      margin_right = std::max(margin_right, right);
   }
   const double plot_w = width_ - margin_left - margin_right;
   const auto   px = [&](double x) { return margin_left + (x - x_lo) / (x_hi - x_lo) * plot_w; };
   const auto   py = [&](double y) { return margin_top + (y_hi - y) / (y_hi - y_lo) * plot_h; };
   const auto   stroke_attributes = [](const Stroke &s) {
      std::string a =
          fmt::format(R"( stroke="{}" stroke-width="{:.2f}" fill="none")", s.color, s.width);
      if (!s.dash.empty())
         a += fmt::format(R"( stroke-dasharray="{}")", s.dash);
      if (s.opacity < 1.0)
         a += fmt::format(R"( stroke-opacity="{:.2f}")", s.opacity);
      return a;
   };

   std::string out = fmt::format(
       R"(<svg class="plot" data-plot="{}" role="img" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}">)"
       "\n",
       escape_html(kind_), width_, height_, width_, height_);
   out += fmt::format("<title>{}</title>\n", escape_html(title_));
   out += fmt::format(
       R"(<clipPath id="clip-{0}"><rect x="{1:.1f}" y="{2:.1f}" width="{3:.1f}" height="{4:.1f}"/></clipPath>)"
       "\n",
       escape_html(id_), margin_left, margin_top, plot_w, plot_h);
   out +=
       fmt::format(R"(<rect class="frame" x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}"/>)"
                   "\n",
                   margin_left, margin_top, plot_w, plot_h);
   const auto x_labels = tick_labels(x_ticks), y_labels = tick_labels(y_ticks);
   for (std::size_t i = 0; i < x_ticks.size(); ++i) {
      const double x = px(x_ticks[i]);
      out += fmt::format(
          R"(<line class="grid" x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}"/>)"
          R"(<text class="tick" x="{0:.1f}" y="{3:.1f}" text-anchor="middle">{4}</text>)"
          "\n",
          x, margin_top, margin_top + plot_h, margin_top + plot_h + 14, x_labels[i]);
   }
   for (std::size_t i = 0; i < y_ticks.size(); ++i) {
      const double y = py(y_ticks[i]);
      out +=
          fmt::format(R"(<line class="grid" x1="{0:.1f}" y1="{1:.1f}" x2="{2:.1f}" y2="{1:.1f}"/>)"
                      R"(<text class="tick" x="{3:.1f}" y="{4:.1f}" text-anchor="end">{5}</text>)"
                      "\n",
                      margin_left, y, margin_left + plot_w, margin_left - 5, y + 4, y_labels[i]);
   }
   out += fmt::format(R"~(<g clip-path="url(#clip-{})">)~"
                      "\n",
                      escape_html(id_));
   for (const auto &item : items_) {
      switch (item.kind) {
      case Item::Kind::line: {
         std::string d;
         bool        pen_down = false;
         for (std::size_t i = 0; i < std::min(item.x.size(), item.y.size()); ++i) {
            if (!std::isfinite(item.x[i]) || !std::isfinite(item.y[i])) {
               pen_down = false;
               continue;
            }
            d += fmt::format("{}{:.1f},{:.1f}", pen_down ? " L" : (d.empty() ? "M" : " M"),
                             px(item.x[i]), py(item.y[i]));
            pen_down = true;
         }
         out += fmt::format(R"(<path d="{}"{} stroke-linejoin="round"/>)"
                            "\n",
                            d, stroke_attributes(item.stroke));
         break;
      }
      case Item::Kind::band: {
         std::string d;
         for (std::size_t i = 0; i < item.x.size(); ++i)
            d += fmt::format("{}{:.1f},{:.1f}", i ? " L" : "M", px(item.x[i]), py(item.y2[i]));
         for (std::size_t i = item.x.size(); i-- > 0;)
            d += fmt::format(" L{:.1f},{:.1f}", px(item.x[i]), py(item.y[i]));
         out += fmt::format(R"(<path d="{} Z" fill="{}" fill-opacity="{:.2f}" stroke="none"/>)"
                            "\n",
                            d, item.fill, item.stroke.opacity);
         break;
      }
      case Item::Kind::horizontal:
         out += fmt::format(R"(<path d="M{:.1f},{:.1f} L{:.1f},{:.1f}"{}/>)"
                            "\n",
                            margin_left, py(item.value), margin_left + plot_w, py(item.value),
                            stroke_attributes(item.stroke));
         break;
      case Item::Kind::segment:
         out += fmt::format(R"(<path d="M{:.1f},{:.1f} L{:.1f},{:.1f}"{} stroke-linecap="round"/>)"
                            "\n",
                            px(item.x[0]), py(item.y[0]), px(item.x[1]), py(item.y[1]),
                            stroke_attributes(item.stroke));
         break;
      case Item::Kind::marker:
         out += fmt::format(
             R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="{}" stroke="#222" stroke-width="0.8"/>)"
             "\n",
             px(item.x[0]), py(item.y[0]), item.value, item.fill);
         break;
      }
   }
   out += "</g>\n";
   // Marker labels outside the clip path, beside their marker on the side where they fit.
   for (const auto &item : items_) {
      if (item.kind != Item::Kind::marker || item.label.empty() || !std::isfinite(item.x[0]) ||
          !std::isfinite(item.y[0]))
         continue;
      const double w = text_width(item.label, label_font);
      const double x = px(item.x[0]), y = std::clamp(py(item.y[0]) - 6, 12.0, height_ - 4);
      const bool   right = x + 6 + w <= width_ - 2;
      out += fmt::format(
          R"(<text class="label" x="{:.1f}" y="{:.1f}"{}{}>{}</text>)"
          "\n",
          right ? x + 6 : std::max(2.0 + w, x - 6), y, right ? "" : R"( text-anchor="end")",
          fit_attributes(item.label, label_font, width_ - 4), escape_html(item.label));
   }
   // The title from the frame's left edge, or from the svg's when it is longer; squeezed when it
   // is longer still.
   const double title_w = text_width(title_, title_font, true);
   const double title_x = title_w <= width_ - margin_left - 4 ? margin_left : 4.0;
   out += fmt::format(R"(<text class="title" x="{:.1f}" y="17"{}>{}</text>)"
                      "\n",
                      title_x, fit_attributes(title_, title_font, width_ - title_x - 4, true),
                      escape_html(title_));
   out += fmt::format(R"(<text class="axis" x="{:.1f}" y="{:.1f}" text-anchor="middle"{}>{}</text>)"
                      "\n",
                      margin_left + plot_w / 2, height_ - 6,
                      fit_attributes(x_label_, axis_font, plot_w), escape_html(x_label_));
   out += fmt::format(
       R"~(<text class="axis" transform="translate(13,{:.1f}) rotate(-90)" text-anchor="middle"{}>{}</text>)~"
       "\n",
       margin_top + plot_h / 2, fit_attributes(y_label_, axis_font, plot_h + 8),
       escape_html(y_label_));
   out += "</svg>\n";
   return out;
}

} // namespace segue::report
