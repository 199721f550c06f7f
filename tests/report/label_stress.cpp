// Plots whose labels are hard to fit, printed as an HTML fragment that check_report.py appends to
// the report it checks in headless Chromium (every <text> inside its <svg>, no two overlapping):
// long negative tick values, wide labels at the right edge, a title longer than its plot, marker
// labels at the corners, an axis label longer than its axis. The report's SvgPlot, as the report
// uses it.
#include "svg_plot.hpp"

#include <cstdio>
#include <string>

int main() {
   using segue::report::Stroke;
   using segue::report::SvgPlot;
   std::string out = "<div class=\"plots\" id=\"label-stress\">\n";
   {
      SvgPlot p("stress", "stress-negative", 240, 180);
      p.line({0.0, 1.0, 2.0}, {-12345.6, -12345.1, -12344.2}, Stroke{});
      p.set_title("l_arm_shoulder_pitch_joint: margin 0.00123 rad");
      p.set_labels("time [s]", "q [rad]");
      out += p.render();
   }
   {
      SvgPlot p("stress", "stress-right-edge", 240, 180);
      p.line({-0.000123, -0.0001013}, {1.234e-7, -3.456e-7}, Stroke{});
      p.set_title("tiny values");
      p.set_labels("x", "y");
      out += p.render();
   }
   {
      SvgPlot p("stress", "stress-markers", 300, 220);
      p.line({0.0, 1.0}, {0.0, 1.0}, Stroke{});
      p.marker(1.0, 1.0, "#d62728", "rest_position, bottle_returned, hand_closed_at_grasp");
      p.marker(0.0, 0.0, "#fff", "start");
      p.marker(1.0, 0.0, "#d62728", "place_position_reached");
      p.set_equal_aspect();
      p.set_title("markers at the corners");
      p.set_labels("tool.position[0]", "tool.position[1]");
      out += p.render();
   }
   {
      SvgPlot p("stress", "stress-axis", 240, 140);
      p.line({1000.0, 250000.0}, {-1.5e6, 2.5e6}, Stroke{});
      p.set_title("wide numbers");
      p.set_labels("a long label of the time axis [s]", "a long label of the value axis [rad]");
      out += p.render();
   }
   {
      SvgPlot p("stress", "stress-constant", 240, 180); // a joint that barely moves
      p.line({0.0, 1.0, 2.0}, {-1.5707963, -1.5707, -1.5707963}, Stroke{});
      p.set_title("nearly constant");
      p.set_labels("time [s]", "q [rad]");
      out += p.render();
   }
   out += "</div>\n";
   std::fputs(out.c_str(), stdout);
   return 0;
}
