#pragma once
// The walking examples' --animate: a run drawn by gnuplot, as a GIF (its gif terminal, `animate`)
// or as an MP4 (pngcairo frames encoded by ffmpeg, H.264, 20 frames per second).
// Each frame shows the robot with its stance leg, swing leg and body in distinct colours, the
// ground with the friction patch marked, the ground reaction force at the stance foot inside its
// friction cone (the arrow turns red when it leaves the cone), the thrust of each thruster, and a
// bar for each component of the primer's offset σ. Planar robots are drawn in the x-z plane, the
// VLIP in a 3D view.
// With --animate=html the runs go to one 3D viewer instead (primer/viewer/html_viewer.hpp).
//   animation::Recorder rec(model, figure);  rec.add(...) every tick;  animation::writeRuns(...)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include "primer/viewer/html_viewer.hpp"
#include "primer/viewer/recording.hpp"

namespace animation {

// The recording moved to the library (primer/viewer/recording.hpp), where the Python module and
// the HTML viewer use it too; the examples keep their names.
using primer::viewer::Figure;
using primer::viewer::fiveLinkFigure;
using primer::viewer::Frame;
using primer::viewer::Point;
using primer::viewer::Polyline;
using primer::viewer::Recorder;
using primer::viewer::Run;
using primer::viewer::Style;
using primer::viewer::threeLinkFigure;
using primer::viewer::vlipFigure;

namespace detail {

/// Inline data for one plot element ('-'); a NaN point breaks the line (a blank line).
inline void line(std::ostream& o, const std::vector<Eigen::Vector3d>& pts, bool spatial) {
  for (const Eigen::Vector3d& p : pts) {
    if (!p.allFinite()) o << "\n";
    else if (spatial) o << p.x() << " " << p.y() << " " << p.z() << "\n";
    else o << p.x() << " " << p.z() << "\n";
  }
  o << "e\n";
}

using primer::viewer::patchIntervals;

}  // namespace detail

/// Writes the frames as an animation with gnuplot (script beside it, `.gp`): a GIF, or for a
/// `.mp4` path PNG frames (in `<name>_frames/`, removed after) that ffmpeg encodes. Returns false,
/// with a warning on stderr, when gnuplot or ffmpeg is missing or fails.
inline bool write(const std::filesystem::path& path, const Run& run) {
  const std::vector<Frame>& fs = run.frames;
  const Style& st = run.style;
  if (fs.empty()) return false;
  const bool sp = run.spatial, mp4 = path.extension() == ".mp4";
  const std::string size = sp ? "720,540" : "800,420";
  std::filesystem::path script = path, frame_dir = path;
  script.replace_extension(".gp");
  frame_dir.replace_extension();
  frame_dir += "_frames";
  auto have = [](const char* tool) {
    if (std::system(("command -v " + std::string(tool) + " >/dev/null 2>&1").c_str()) == 0) return true;
    std::fprintf(stderr, "warning: %s not found, no animation written\n", tool);
    return false;
  };
  if (!have("gnuplot") || (mp4 && !have("ffmpeg"))) return false;
  std::ofstream o(script);
  if (mp4) {
    std::error_code ec;
    std::filesystem::remove_all(frame_dir, ec);
    std::filesystem::create_directories(frame_dir, ec);
    o << "set terminal pngcairo size " << size << " noenhanced font ',10'\n";
  } else {
    o << "set terminal gif animate delay 5 optimize size " << size << " noenhanced font ',10'\n"
      << "set output '" << path.string() << "'\n";
  }
  o << "unset key\nset style fill solid 0.8 noborder\n";
  const auto patches = detail::patchIntervals(fs);
  const double fscale = 0.5 / st.weight, tscale = 0.3 / std::max(st.max_thrust, 1e-9);
  double top = 1.0;  // the highest point of the run: the view's height
  for (const Frame& f : fs)
    for (const auto* ls : {&f.stance, &f.swing, &f.body})
      for (const auto& l : *ls)
        for (const Eigen::Vector3d& p : l) top = std::max(top, p.z());
  top += 0.15;
  for (std::size_t k = 0; k < fs.size(); ++k) {
    const Frame& f = fs[k];
    const double cx = f.foot.x() + 0.3;
    if (mp4) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%05zu.png", k);
      o << "set output '" << (frame_dir / name).string() << "'\n";
    }
    o << "set multiplot\nunset arrow\nunset object\nunset label\n";
    // The robot.
    const bool bars = f.sigma.size() > 0;
    o << "set origin 0,0\nset size " << (sp || !bars ? "1,1" : "0.72,1") << "\n";
    const bool cone = std::isfinite(f.mu);  // a walk without a friction model has no cone
    if (cone) o << "set title sprintf('" << st.title << "   t = %.2f s   mu = %.2f', " << f.t << ", " << f.mu << ")\n";
    else o << "set title sprintf('" << st.title << "   t = %.2f s', " << f.t << ")\n";
    const double ratio = std::hypot(f.grf.x(), f.grf.y()) / std::max(f.grf.z(), 1e-9);
    const char* grf_colour = f.grf.z() > 0 && (!cone || ratio <= f.mu) ? "#1a7f37" : "#d1242f";
    const Eigen::Vector3d tip = f.foot + fscale * f.grf;
    if (!sp) {
      o << "set size ratio -1\nset xrange [" << cx - 1.2 << ":" << cx + 1.2 << "]\nset yrange [-0.1:1.5]\n"
        << "set xlabel 'x (m)'\nset ylabel 'z (m)'\n";
      int obj = 1;
      o << "set object " << obj++ << " rect from " << cx - 5 << ",-0.1 to " << cx + 5
        << ",0 fc rgb '#8c6d46' behind\n";
      for (const auto& [a, b] : patches)
        if (b > cx - 5 && a < cx + 5)
          o << "set object " << obj++ << " rect from " << std::max(a, cx - 5) << ",-0.1 to " << std::min(b, cx + 5)
            << ",0 fc rgb '#6fa8dc' behind\n";
      for (const auto& [a, b] : patches)
        if (b > cx - 1.2 && a < cx + 1.2)
          o << "set label " << obj << " 'low-friction patch' at " << std::max(a + 0.03, cx - 1.15) << ",-0.05 front tc rgb 'white'\n";
      const double L = 0.35, a = cone ? std::atan(f.mu) : 0.0;
      if (cone)
        o << "set arrow 1 from " << f.foot.x() << "," << f.foot.z() << " rto " << -L * std::sin(a) << "," << L * std::cos(a)
        << " nohead dt 2 lc rgb '#555555'\n"
        << "set arrow 2 from " << f.foot.x() << "," << f.foot.z() << " rto " << L * std::sin(a) << "," << L * std::cos(a)
        << " nohead dt 2 lc rgb '#555555'\n";
      o << "set arrow 3 from " << f.foot.x() << "," << f.foot.z() << " to " << tip.x() << "," << tip.z() << " lw 3 lc rgb '"
        << grf_colour << "' front\n";
      int arrow = 4;
      for (const auto& [p, F] : f.thrusts)
        if (F.norm() > 1e-6)
          o << "set arrow " << arrow++ << " from " << p.x() << "," << p.z() << " rto " << tscale * F.x() << ","
            << tscale * F.z() << " lw 3 lc rgb '#a020f0' front\n";
      o << "plot '-' w lines lw 4 lc rgb '#1f5fbf', '-' w lines lw 4 lc rgb '#f28e2b', '-' w lines lw 5 lc rgb '#333333'\n";
    } else {
      o << "set view 72,25\nset view equal xyz\nset xrange [" << cx - 0.9 << ":" << cx + 0.9 << "]\nset yrange [-0.9:0.9]\n"
        << "set zrange [0:" << top << "]\nset xyplane at 0\nset xlabel 'x (m)'\nset ylabel 'y (m)'\nset zlabel 'z (m)'\n";
      int arrow = 1;
      o << "set arrow " << arrow++ << " from " << f.foot.x() << "," << f.foot.y() << "," << f.foot.z() << " to " << tip.x()
        << "," << tip.y() << "," << tip.z() << " lw 3 lc rgb '" << grf_colour << "' front\n";
      for (const auto& [p, F] : f.thrusts)
        if (F.norm() > 1e-6)
          o << "set arrow " << arrow++ << " from " << p.x() << "," << p.y() << "," << p.z() << " rto " << tscale * F.x()
            << "," << tscale * F.y() << "," << tscale * F.z() << " lw 3 lc rgb '#a020f0' front\n";
      o << "splot '-' w lines lw 4 lc rgb '#1f5fbf', '-' w lines lw 4 lc rgb '#f28e2b', '-' w lines lw 5 lc rgb '#333333', "
        << "'-' w lines dt 2 lc rgb '#555555', '-' w lines lw 2 lc rgb '#8c6d46', '-' w lines lw 3 lc rgb '#6fa8dc'\n";
    }
    auto polylines = [&](const std::vector<std::vector<Eigen::Vector3d>>& ls) {
      std::vector<Eigen::Vector3d> all;
      for (const auto& l : ls) {
        all.insert(all.end(), l.begin(), l.end());
        all.push_back(Eigen::Vector3d::Constant(NAN));
      }
      detail::line(o, all, sp);
    };
    polylines(f.stance);
    polylines(f.swing);
    polylines(f.body);
    if (sp) {
      // The friction cone (a circle of radius μ L at height L, and four generators), the ground
      // under the camera and the patch outlines.
      const double L = 0.35;
      std::vector<Eigen::Vector3d> circle{Eigen::Vector3d::Constant(NAN)};
      for (int k = 0; k <= 24 && cone; ++k) {
        const double a = 2 * M_PI * k / 24;
        circle.push_back(f.foot + Eigen::Vector3d(f.mu * L * std::cos(a), f.mu * L * std::sin(a), L));
      }
      for (int k = 0; k < 4 && cone; ++k) {
        circle.push_back(Eigen::Vector3d::Constant(NAN));
        circle.push_back(f.foot);
        circle.push_back(circle[std::size_t(1 + 6 * k)]);
      }
      detail::line(o, circle, true);
      detail::line(o, {{cx - 0.9, -0.9, 0}, {cx + 0.9, -0.9, 0}, {cx + 0.9, 0.9, 0}, {cx - 0.9, 0.9, 0}, {cx - 0.9, -0.9, 0}},
                   true);
      std::vector<Eigen::Vector3d> pl;
      for (const auto& [a, b] : patches) {
        const double lo = std::max(a, cx - 0.9), hi = std::min(b, cx + 0.9);
        if (hi <= lo) continue;
        pl.insert(pl.end(), {{lo, -0.9, 0}, {hi, -0.9, 0}, {hi, 0.9, 0}, {lo, 0.9, 0}, {lo, -0.9, 0}});
        pl.push_back(Eigen::Vector3d::Constant(NAN));
      }
      if (pl.empty()) pl.push_back(Eigen::Vector3d::Constant(NAN));
      detail::line(o, pl, true);
    }
    // The σ bars (horizontal, named on the y axis).
    const int n = int(f.sigma.size());
    if (n > 0) {
      o << "unset arrow\nunset object\nunset label\nset origin " << (sp ? "0.70,0.62" : "0.72,0.25") << "\nset size "
        << (sp ? "0.29,0.33" : "0.27,0.6") << "\nset size noratio\nset title 'sigma'\nset xlabel ''\nset ylabel ''\n"
        << "set yrange [-0.5:" << n - 0.5 << "] reverse\nset xrange [" << -st.sigma_range << ":" << st.sigma_range << "]\n"
        << "set xtics " << st.sigma_range << " format '%.2f' font ',8'\nset ytics (";
      for (int j = 0; j < n; ++j)
        o << (j ? ", " : "") << "'" << (j < int(st.sigma_names.size()) ? st.sigma_names[std::size_t(j)] : std::to_string(j))
          << "' " << j;
      o << ") font ',8'\nplot '-' using (0):1:(0):2:($1-0.3):($1+0.3) with boxxyerror lc rgb '#4e79a7'\n";
      for (int j = 0; j < n; ++j) o << j << " " << f.sigma(j) << "\n";
      o << "e\nset xtics auto format '% h'\nset ytics auto\nset yrange [*:*] noreverse\n";
    }
    o << "unset multiplot\n";
  }
  o << "set output\n";
  o.close();
  if (!o) {
    std::fprintf(stderr, "warning: cannot write %s\n", script.string().c_str());
    return false;
  }
  if (std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str()) != 0) {
    std::fprintf(stderr, "warning: gnuplot failed on %s\n", script.string().c_str());
    return false;
  }
  if (!mp4) return true;
  // H.264 in yuv420p, the format every player reads (it needs even frame sizes, as both are).
  const std::string encode = "ffmpeg -loglevel error -y -framerate 20 -i '" + (frame_dir / "frame_%05d.png").string() +
                             "' -c:v libx264 -pix_fmt yuv420p '" + path.string() + "'";
  const bool ok = std::system(encode.c_str()) == 0;
  if (!ok) std::fprintf(stderr, "warning: ffmpeg failed on the frames in %s\n", frame_dir.string().c_str());
  std::error_code ec;
  if (ok) std::filesystem::remove_all(frame_dir, ec);
  return ok;
}

inline bool write(const std::filesystem::path& path, const Recorder& rec, const Style& st) { return write(path, rec.run(st)); }

/// An example's runs written in the format of --animate (example_cli.hpp): for ".gif" and ".mp4"
/// one file per run, OUT/<base>_<name><ext> (OUT/<base><ext> for a run without a name); for
/// ".html" one viewer, OUT/<base>.html, with the runs side by side. Prints "animation: <path>"
/// for each file written (python/tests/test_animation.py and test_viewer.py read those lines).
inline void writeRuns(const std::filesystem::path& out, const std::string& base, const std::string& ext,
                      const std::vector<std::pair<std::string, Run>>& runs) {
  if (ext == ".html") {
    std::vector<Run> all;
    for (const auto& r : runs) all.push_back(r.second);
    const std::filesystem::path html = out / (base + ext);
    if (primer::viewer::writeHtml(html, all, base)) std::printf("animation: %s\n", html.string().c_str());
    return;
  }
  for (const auto& [name, run] : runs) {
    const std::filesystem::path file = out / (base + (name.empty() ? "" : "_" + name) + ext);
    if (write(file, run)) std::printf("animation: %s\n", file.string().c_str());
  }
}

}  // namespace animation
