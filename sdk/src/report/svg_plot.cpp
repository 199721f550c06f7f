#include "svg_plot.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace segue::report {
namespace {

constexpr double margin_left = 58, margin_right = 14, margin_top = 28, margin_bottom = 40;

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

std::string tick_label(double v) {
   return fmt::format("{:.4g}", v);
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
   const double plot_w = width_ - margin_left - margin_right;
   const double plot_h = height_ - margin_top - margin_bottom;
   double       x_lo = x_lo_, x_hi = x_hi_, y_lo = y_lo_, y_hi = y_hi_;
   const auto   pad = [](double &lo, double &hi) {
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
   if (equal_aspect_) {
      // Widen the tighter axis so that a data unit has one length in pixels.
      const double scale = std::max((x_hi - x_lo) / plot_w, (y_hi - y_lo) / plot_h);
      const double cx = 0.5 * (x_lo + x_hi), cy = 0.5 * (y_lo + y_hi);
      x_lo = cx - 0.5 * scale * plot_w;
      x_hi = cx + 0.5 * scale * plot_w;
      y_lo = cy - 0.5 * scale * plot_h;
      y_hi = cy + 0.5 * scale * plot_h;
   }
   const auto px = [&](double x) { return margin_left + (x - x_lo) / (x_hi - x_lo) * plot_w; };
   const auto py = [&](double y) { return margin_top + (y_hi - y) / (y_hi - y_lo) * plot_h; };
   const auto stroke_attributes = [](const Stroke &s) {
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
   for (double t : nice_ticks(x_lo, x_hi, 6)) {
      const double x = px(t);
      out += fmt::format(
          R"(<line class="grid" x1="{0:.1f}" y1="{1:.1f}" x2="{0:.1f}" y2="{2:.1f}"/>)"
          R"(<text class="tick" x="{0:.1f}" y="{3:.1f}" text-anchor="middle">{4}</text>)"
          "\n",
          x, margin_top, margin_top + plot_h, margin_top + plot_h + 14, tick_label(t));
   }
   for (double t : nice_ticks(y_lo, y_hi, 5)) {
      const double y = py(t);
      out +=
          fmt::format(R"(<line class="grid" x1="{0:.1f}" y1="{1:.1f}" x2="{2:.1f}" y2="{1:.1f}"/>)"
                      R"(<text class="tick" x="{3:.1f}" y="{4:.1f}" text-anchor="end">{5}</text>)"
                      "\n",
                      margin_left, y, margin_left + plot_w, margin_left - 5, y + 4, tick_label(t));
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
             R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="{}" stroke="#222" stroke-width="0.8"/>)",
             px(item.x[0]), py(item.y[0]), item.value, item.fill);
         if (!item.label.empty())
            out += fmt::format(R"(<text class="label" x="{:.1f}" y="{:.1f}">{}</text>)",
                               px(item.x[0]) + 6, py(item.y[0]) - 6, escape_html(item.label));
         out += "\n";
         break;
      }
   }
   out += "</g>\n";
   out += fmt::format(R"(<text class="title" x="{:.1f}" y="17">{}</text>)"
                      "\n",
                      margin_left, escape_html(title_));
   out += fmt::format(R"(<text class="axis" x="{:.1f}" y="{:.1f}" text-anchor="middle">{}</text>)"
                      "\n",
                      margin_left + plot_w / 2, height_ - 6, escape_html(x_label_));
   out += fmt::format(
       R"~(<text class="axis" transform="translate(13,{:.1f}) rotate(-90)" text-anchor="middle">{}</text>)~"
       "\n",
       margin_top + plot_h / 2, escape_html(y_label_));
   out += "</svg>\n";
   return out;
}

} // namespace segue::report
