#pragma once
// The 3D viewer of recorded walks (recording.hpp): one self-contained HTML file, opened from
// file:// with no server and no network. It inlines three.js, read at write time from Debian's
// libjs-three (nothing vendored), and the runs as JSON; the page (html_page.hpp) draws them side
// by side with one time slider, play/pause and an orbit camera that follows each robot.
//   viewer::writeHtml("out/five_link_primer.html", {unprimed.run(st_u), primed.run(st_p)}, "title");
// Header-only in both link modes (docs/architecture.md).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "primer/viewer/html_page.hpp"
#include "primer/viewer/recording.hpp"

namespace primer::viewer {

/// Where three.js is read from: $PRIMER_THREE_JS if set, else Debian's libjs-three.
inline std::string threeJsPath() {
  const char* env = std::getenv("PRIMER_THREE_JS");
  return env && *env ? env : "/usr/share/javascript/three/three.min.js";
}

namespace html_detail {

/// A JSON number; NaN and infinities are null (JSON has neither).
inline void num(std::ostream& o, double v) {
  if (!std::isfinite(v)) {
    o << "null";
    return;
  }
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  o << b;
}

inline void vec(std::ostream& o, const Eigen::Vector3d& p) {
  o << "[";
  num(o, p.x());
  o << ",";
  num(o, p.y());
  o << ",";
  num(o, p.z());
  o << "]";
}

/// A JSON string that is also safe inside <script> ('<' escaped, so no "</script>").
inline void str(std::ostream& o, const std::string& s) {
  o << '"';
  for (const char c : s) {
    if (c == '"' || c == '\\') o << '\\' << c;
    else if (c == '<') o << "\\u003c";
    else if (c == '\n') o << "\\n";
    else if (static_cast<unsigned char>(c) < 0x20) o << ' ';
    else o << c;
  }
  o << '"';
}

inline void lines(std::ostream& o, const std::vector<std::vector<Eigen::Vector3d>>& ls) {
  o << "[";
  for (std::size_t i = 0; i < ls.size(); ++i) {
    o << (i ? ",[" : "[");
    for (std::size_t k = 0; k < ls[i].size(); ++k) {
      if (k) o << ",";
      vec(o, ls[i][k]);
    }
    o << "]";
  }
  o << "]";
}

/// The runs as the page's DATA object.
inline std::string json(const std::vector<Run>& runs, const std::string& title) {
  std::ostringstream o;
  o << "{\"title\":";
  str(o, title);
  o << ",\"runs\":[";
  for (std::size_t r = 0; r < runs.size(); ++r) {
    const Run& run = runs[r];
    o << (r ? "," : "") << "{\"name\":";
    str(o, run.style.title);
    o << ",\"spatial\":" << (run.spatial ? "true" : "false") << ",\"weight\":";
    num(o, run.style.weight);
    o << ",\"max_thrust\":";
    num(o, run.style.max_thrust);
    o << ",\"sigma_names\":[";
    for (std::size_t k = 0; k < run.style.sigma_names.size(); ++k) {
      if (k) o << ",";
      str(o, run.style.sigma_names[k]);
    }
    o << "],\"patches\":[";
    const auto patches = patchIntervals(run.frames);
    for (std::size_t k = 0; k < patches.size(); ++k) {
      o << (k ? ",[" : "[");
      num(o, patches[k].first);
      o << ",";
      num(o, patches[k].second);
      o << "]";
    }
    o << "],\"frames\":[";
    for (std::size_t k = 0; k < run.frames.size(); ++k) {
      const Frame& f = run.frames[k];
      o << (k ? ",\n" : "\n") << "{\"t\":";
      num(o, f.t);
      o << ",\"mu\":";
      num(o, f.mu);
      o << ",\"patch\":" << (f.patch ? 1 : 0) << ",\"stance\":";
      lines(o, f.stance);
      o << ",\"swing\":";
      lines(o, f.swing);
      o << ",\"body\":";
      lines(o, f.body);
      o << ",\"foot\":";
      vec(o, f.foot);
      o << ",\"grf\":";
      vec(o, f.grf);
      o << ",\"thrusts\":[";
      for (std::size_t j = 0; j < f.thrusts.size(); ++j) {
        o << (j ? ",[" : "[");
        vec(o, f.thrusts[j].first);
        o << ",";
        vec(o, f.thrusts[j].second);
        o << "]";
      }
      o << "],\"sigma\":[";
      for (Eigen::Index j = 0; j < f.sigma.size(); ++j) {
        if (j) o << ",";
        num(o, f.sigma(j));
      }
      o << "]}";
    }
    o << "]}";
  }
  o << "]}";
  return o.str();
}

}  // namespace html_detail

/// Writes the runs (each with its title in Style::title, drawn left to right) as one HTML file.
/// Returns false, with a warning on stderr, when three.js (Debian package libjs-three) is
/// missing, a run has no frames, or the file cannot be written.
inline bool writeHtml(const std::filesystem::path& path, const std::vector<Run>& runs, const std::string& title,
                      const std::string& three_js = threeJsPath()) {
  if (runs.empty()) return false;
  for (const Run& r : runs)
    if (r.frames.empty()) {
      std::fprintf(stderr, "warning: run '%s' has no frames, no viewer written\n", r.style.title.c_str());
      return false;
    }
  std::ifstream js(three_js, std::ios::binary);
  std::stringstream three;
  three << js.rdbuf();
  if (!js || three.str().find("REVISION") == std::string::npos) {
    std::fprintf(stderr,
                 "warning: three.js not found at %s (install the Debian package libjs-three), no viewer written\n",
                 three_js.c_str());
    return false;
  }
  std::ofstream o(path, std::ios::binary);
  o << html_page::head << "<title>";
  for (const char c : title) o << (c == '<' ? ' ' : c);
  o << "</title>\n" << html_page::style << html_page::body << "<script>\n" << three.str() << "\n</script>\n<script>\nconst DATA = "
    << html_detail::json(runs, title) << ";\n</script>\n<script>\n" << html_page::script << "</script>\n</body>\n</html>\n";
  o.close();
  if (!o) {
    std::fprintf(stderr, "warning: cannot write %s\n", path.string().c_str());
    return false;
  }
  return true;
}

}  // namespace primer::viewer
