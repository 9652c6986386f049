#pragma once
// The command line every example shares: `NAME [--help] [--animate[=gif|mp4|html]] [OUT_DIR]` (--animate
// only where the example walks). The output folder (default out/) is created and checked for writing
// before any work, so a run that could not save its results fails at once, with one line and exit
// status 2.
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

namespace example_cli {

/// The output folder from argv, or exits: 0 after --help (usage printed), 2 for an unknown
/// option, extra arguments, or a folder that cannot be created or written. With `animate`
/// non-null the example also takes --animate (a GIF of its run), --animate=mp4 (an MP4) or
/// --animate=html (a 3D viewer of its runs side by side, primer/viewer/html_viewer.hpp) and sets
/// *animate to the animation's file extension (".gif", ".mp4", ".html"; empty: none).
inline std::filesystem::path outputFolder(int argc, char** argv, const char* name, const char* what,
                                          std::string* animate = nullptr) {
  namespace fs = std::filesystem;
  const auto usage = [&](std::ostream& os) {
    os << "usage: " << name << " [--help]" << (animate ? " [--animate[=gif|mp4|html]]" : "") << " [OUT_DIR]\n  " << what
       << "\n  OUT_DIR    folder for the CSV and PNG files (default: out); created if missing\n";
    if (animate)
      os << "  --animate  also write an animation of the run into OUT_DIR: a GIF (gnuplot), or with\n"
         << "             --animate=mp4 an MP4 (gnuplot's PNG frames encoded by ffmpeg), or with\n"
         << "             --animate=html one HTML file, a 3D viewer of the runs side by side\n"
         << "             (three.js from Debian's libjs-three inlined: no server, no network)\n";
  };
  fs::path out = "out";
  int positional = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "-h" || a == "--help") {
      usage(std::cout);
      std::exit(0);
    }
    if (animate && (a == "--animate" || a.rfind("--animate=", 0) == 0)) {
      const std::string format = a == "--animate" ? "gif" : a.substr(10);
      if (format != "gif" && format != "mp4" && format != "html") {
        std::cerr << name << ": --animate=" << format << ": the formats are gif, mp4 and html\n";
        std::exit(2);
      }
      *animate = "." + format;
      continue;
    }
    if (!a.empty() && a[0] == '-') {
      std::cerr << name << ": unknown option '" << a << "' (try --help)\n";
      std::exit(2);
    }
    if (++positional > 1) {
      std::cerr << name << ": more than one output folder given (try --help)\n";
      std::exit(2);
    }
    out = a;
  }
  std::error_code ec;
  fs::create_directories(out, ec);
  const fs::path probe = out / ".primer_write_test";
  bool ok = !ec;
  if (ok) {
    std::ofstream f(probe);
    ok = bool(f << "ok\n");
  }
  if (!ok) {
    std::cerr << name << ": cannot write to the output folder '" << out.string()
              << "' (" << (ec ? ec.message() : std::string("permission denied or not a folder"))
              << "); give another folder as the first argument\n";
    std::exit(2);
  }
  fs::remove(probe, ec);
  return out;
}

}  // namespace example_cli
