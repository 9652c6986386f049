#pragma once
// A figure of constraint panels, unprimed and primed side by side (gnuplot, one script): one row
// per kind of constraint (forces in N, state bounds in their units, torques in N m, thrusts in N),
// each with its bounds drawn, the same y scale in both columns, distinct colours and dash types,
// and one time axis notation, "t (s)".
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

namespace panels {

/// A curve: a gnuplot `using` expression on a run's CSV (e.g. "1:(abs($5))") and its title.
struct Curve {
  std::string expr, title;
};

/// A row: its y label with the unit, the run's curves, and the bounds (expressions, usually
/// constants or a column such as μ F_n, drawn black and dashed).
struct Panel {
  std::string ylabel;
  std::vector<Curve> curves, bounds;
};

/// 1-based column of `name` in a CSV header (for the `using` expressions); throws if absent.
inline int column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return int(i) + 1;
  throw std::invalid_argument("panels: no column '" + name + "'");
}

/// Writes `png` from the two runs' CSV files (left: unprimed, right: primed; both over [0, t_end],
/// so a run that ended early shows where) with a script beside it; a missing gnuplot is a
/// warning, not an error.
inline void sideBySide(const std::filesystem::path& png, const std::string& title, const std::string& left_csv,
                       const std::string& right_csv, const std::vector<Panel>& rows, double t_end,
                       const std::string& left = "unprimed", const std::string& right = "primed") {
  std::filesystem::path script = png;
  script.replace_extension(".gp");
  std::ofstream g(script);
  const char* colours[] = {"#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#b07aa1", "#edc948", "#9c755f"};
  g << "set datafile separator ','\nset key autotitle columnhead\nset grid\nset format y '%g'\nL='" << left_csv << "'\nR='" << right_csv
    << "'\n";
  auto plotRow = [&](const Panel& p, const char* file, bool both) {
    g << "plot ";
    bool first = true;
    for (int pass = 0; pass < (both ? 2 : 1); ++pass) {
      const char* f = both ? (pass ? "R" : "L") : file;
      for (std::size_t k = 0; k < p.curves.size(); ++k) {
        g << (first ? "" : ", ") << f << " u " << p.curves[k].expr << " w l lw 1.5 lc rgb '" << colours[k % 8]
          << "' dt " << 1 + int(k / 8) << " t '" << p.curves[k].title << "'";
        first = false;
      }
    }
    for (std::size_t k = 0; k < p.bounds.size(); ++k)
      g << ", " << file << " u " << p.bounds[k].expr << " w l lw 2 lc rgb 'black' dt 2 t '" << p.bounds[k].title << "'";
    g << "\n";
  };
  // First pass, into a table: each row's y range over both runs and its bounds.
  for (std::size_t r = 0; r < rows.size(); ++r) {
    g << "set table $scratch\n";
    plotRow(rows[r], "R", true);
    g << "unset table\nlo" << r << " = GPVAL_Y_MIN\nhi" << r << " = GPVAL_Y_MAX\n";
  }
  g << "set terminal pngcairo noenhanced size 1400," << 180 + 230 * rows.size() << "\nset output '" << png.string()
    << "'\nset xrange [0:" << t_end << "]\nset multiplot layout " << rows.size() << ",2 title '" << title << "'\n";
  for (std::size_t r = 0; r < rows.size(); ++r) {
    g << "set yrange [lo" << r << ":hi" << r << "]\n";
    g << (r + 1 == rows.size() ? "set xlabel 't (s)'\n" : "unset xlabel\n");
    for (int side = 0; side < 2; ++side) {  // equal plot areas: the key sits right of the right one
      g << (side ? "set lmargin at screen 0.47\nset rmargin at screen 0.83\n"
                 : "set lmargin at screen 0.06\nset rmargin at screen 0.42\n");
      g << (r == 0 ? "set title '" + (side ? right : left) + "'\n" : std::string("unset title\n"));
      g << (side ? "set key outside right top font ',9'\nunset ylabel\n"
                 : "unset key\nset ylabel '" + rows[r].ylabel + "'\n");
      plotRow(rows[r], side ? "R" : "L", false);
    }
  }
  g << "unset multiplot\n";
  g.close();
  if (std::system("command -v gnuplot >/dev/null 2>&1") != 0) {
    std::cerr << "warning: gnuplot not found, skipping " << png.string() << "\n";
    return;
  }
  if (std::system(("gnuplot '" + script.string() + "'").c_str()) != 0)
    std::cerr << "warning: gnuplot failed on " << script.string() << "\n";
}

}  // namespace panels
