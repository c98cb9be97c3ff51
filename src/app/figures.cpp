#include "app/figures.hpp"

#include <fmt/format.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <sstream>

extern char** environ;

namespace sslrl::app {

namespace fs = std::filesystem;

namespace {

constexpr double kPi = 3.14159265358979323846;

// Runs `gnuplot script`, its stderr into `log`; returns the exit status (-1: could not start).
int run_gnuplot(const fs::path& script, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  std::string prog = "gnuplot";
  std::string arg = script.string();
  std::array<char*, 3> argv{prog.data(), arg.data(), nullptr};
  pid_t pid = 0;
  const int rc = posix_spawnp(&pid, "gnuplot", &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) return -1;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return -1;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

struct Figure {
  fs::path svg;
  fs::path src;     // directory of the data and script
  std::string stem;
  std::ostringstream gp;

  Figure(const fs::path& dir, const std::string& name, int width, int height)
      : svg(dir / (name + ".svg")), src(dir / "src"), stem(name) {
    fs::create_directories(src);
    gp << "set terminal svg size " << width << "," << height
       << " fixed background rgb 'white' font 'sans,12'\n";
    gp << "set output " << quoted(svg.string()) << "\n";
  }
  fs::path data(const std::string& suffix) const { return src / (stem + suffix + ".dat"); }
  fs::path draw() {
    const fs::path script = src / (stem + ".gp");
    {
      std::ofstream f(script);
      f << gp.str() << "unset output\n";
      if (!f) throw FigureError(fmt::format("cannot write {}", script.string()));
    }
    const fs::path log = src / (stem + ".log");
    const int rc = run_gnuplot(script, log);
    if (rc != 0) {
      std::ifstream l(log);
      std::string message, line;
      while (std::getline(l, line)) {
        if (!line.empty() && line.find_first_not_of(" ^") != std::string::npos) message = line;
      }
      throw FigureError(rc < 0 ? "cannot run gnuplot (install it: apt-get install gnuplot-nox)"
                               : fmt::format("gnuplot failed on {}: {}", script.string(), message));
    }
    std::error_code ec;
    fs::remove(log, ec);
    return svg;
  }
};

// Field markings as line segments (blank line between segments), for `with lines`.
void write_field(const sim::Model& m, const fs::path& path) {
  std::ofstream f(path);
  const double hl = 0.5 * m.field.length, hw = 0.5 * m.field.width;
  auto seg = [&](sim::Vec2 a, sim::Vec2 b) { f << a.x << ' ' << a.y << '\n' << b.x << ' ' << b.y << "\n\n"; };
  auto rect = [&](double x0, double y0, double x1, double y1) {
    seg({x0, y0}, {x1, y0});
    seg({x1, y0}, {x1, y1});
    seg({x1, y1}, {x0, y1});
    seg({x0, y1}, {x0, y0});
  };
  rect(-hl, -hw, hl, hw);
  seg({0, -hw}, {0, hw});
  const double dd = m.field.defense_area_depth, dw = 0.5 * m.field.defense_area_width;
  rect(-hl, -dw, -hl + dd, dw);
  rect(hl - dd, -dw, hl, dw);
  const double gw = 0.5 * m.field.goal_width, gd = m.field.goal_depth;
  for (double side : {-1.0, 1.0}) {
    seg({side * hl, -gw}, {side * (hl + gd), -gw});
    seg({side * (hl + gd), -gw}, {side * (hl + gd), gw});
    seg({side * (hl + gd), gw}, {side * hl, gw});
  }
  for (int i = 0; i < 48; ++i) {
    const double a0 = 2 * kPi * i / 48, a1 = 2 * kPi * (i + 1) / 48;
    const double r = m.field.center_circle_radius;
    seg({r * std::cos(a0), r * std::sin(a0)}, {r * std::cos(a1), r * std::sin(a1)});
  }
  rect(m.wall_min.x, m.wall_min.y, m.wall_max.x, m.wall_max.y);
}

void field_axes(std::ostream& gp, const sim::Model& m) {
  gp << fmt::format("set xrange [{}:{}]\nset yrange [{}:{}]\n", m.wall_min.x - 0.05, m.wall_max.x + 0.05,
                    m.wall_min.y - 0.05, m.wall_max.y + 0.05);
  gp << "set size ratio -1\nset xlabel 'x (m)'\nset ylabel 'y (m)'\n";
}

}  // namespace

std::string gnuplot_version() {
  const fs::path dir = fs::temp_directory_path();
  const fs::path script = dir / fmt::format("sslrl-gnuplot-probe-{}.gp", getpid());
  const fs::path log = dir / fmt::format("sslrl-gnuplot-probe-{}.log", getpid());
  { std::ofstream(script) << "print GPVAL_VERSION, GPVAL_PATCHLEVEL\n"; }
  const int rc = run_gnuplot(script, log);
  std::string version;
  if (rc == 0) {
    std::ifstream l(log);
    std::getline(l, version);
  }
  std::error_code ec;
  fs::remove(script, ec);
  fs::remove(log, ec);
  return rc == 0 ? "gnuplot " + version : std::string{};
}

fs::path plot_learning_curve(const fs::path& dir, const std::string& stem, const std::string& title,
                             const std::vector<LearningCurvePoint>& curve, double handcoded_rate) {
  Figure fig(dir, stem, 640, 400);
  {
    std::ofstream d(fig.data(""));
    d << "# episodes rate lo hi (percent)\n";
    for (const auto& p : curve) d << p.episodes << ' ' << 100 * p.rate << ' ' << 100 * p.lo << ' ' << 100 * p.hi << '\n';
  }
  fig.gp << "set title " << quoted(title) << " noenhanced\n"
         << "set xlabel 'training episodes'\nset ylabel 'test success rate (%)'\n"
         << "set yrange [0:105]\nset grid\nset key bottom right\n";
  fig.gp << "plot " << quoted(fig.data("").string())
         << " using 1:2:3:4 with yerrorlines lw 2 pt 7 lc rgb '#1f77b4' title 'learned (95% CI)'";
  if (handcoded_rate >= 0) {
    fig.gp << ", " << 100 * handcoded_rate << " with lines dt 2 lw 2 lc rgb '#d62728' title 'hand-coded'";
  }
  fig.gp << "\n";
  return fig.draw();
}

fs::path plot_value_map(const fs::path& dir, const std::string& stem, const std::string& title,
                        const sim::Model& model, const tasks::ValueMap& map, sim::Vec2 ball,
                        sim::Vec2 target, sim::Vec2 heading_dir, const std::vector<sim::Vec2>& others) {
  Figure fig(dir, stem, 760, 520);
  {
    std::ofstream d(fig.data(""));
    for (int iy = 0; iy < map.ny; ++iy) {
      for (int ix = 0; ix < map.nx; ++ix) {
        const double v = map.values[static_cast<std::size_t>(iy * map.nx + ix)];
        d << map.x_at(ix) << ' ' << map.y_at(iy) << ' ';
        if (std::isnan(v)) d << "NaN\n"; else d << v << '\n';
      }
      d << '\n';
    }
  }
  write_field(model, fig.data("_field"));
  {
    std::ofstream d(fig.data("_marks"));
    d << ball.x << ' ' << ball.y << " ball\n" << target.x << ' ' << target.y << " target\n";
    for (const sim::Vec2& o : others) d << o.x << ' ' << o.y << " robot\n";
  }
  field_axes(fig.gp, model);
  fig.gp << "set title " << quoted(title) << " noenhanced\n"
         << "set cblabel 'V(s)'\nset palette rgbformulae 33,13,10\nset key below horizontal\n"
         << fmt::format("set arrow 1 from graph 0.03, graph 0.06 rto first {}, {} lw 2 lc rgb 'black'\n",
                        0.3 * heading_dir.x, 0.3 * heading_dir.y)
         << "set label 1 'agent heading' at graph 0.03, graph 0.03 font 'sans,10'\n";
  fig.gp << "plot " << quoted(fig.data("").string()) << " using 1:2:3 with image notitle, "
         << quoted(fig.data("_field").string()) << " with lines lc rgb '#303030' notitle, "
         << quoted(fig.data("_marks").string())
         << " every ::0::0 using 1:2 with points pt 7 ps 1.2 lc rgb 'orange' title 'ball', "
         << quoted(fig.data("_marks").string())
         << " every ::1::1 using 1:2 with points pt 2 ps 2 lw 2 lc rgb 'black' title 'target', "
         << quoted(fig.data("_marks").string())
         << " every ::2 using 1:2 with points pt 6 ps 2 lw 2 lc rgb 'yellow' title 'keeper / receiver'\n";
  return fig.draw();
}

fs::path plot_trajectories(const fs::path& dir, const std::string& stem, const std::string& title,
                           const sim::Model& model, const std::vector<TrajectoryRecord>& episodes) {
  Figure fig(dir, stem, 760, 520);
  write_field(model, fig.data("_field"));
  field_axes(fig.gp, model);
  fig.gp << "set title " << quoted(title + "\nsolid: agent (dot: start), dashed: ball, dotted: keeper or receiver")
         << " noenhanced font 'sans,11'\nset key outside right top font 'sans,10'\n";
  const std::array<const char*, 6> colours{"#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b"};
  fig.gp << "plot " << quoted(fig.data("_field").string()) << " with lines lc rgb '#909090' notitle";
  for (std::size_t e = 0; e < episodes.size(); ++e) {
    const TrajectoryRecord& t = episodes[e];
    const std::string colour = colours[e % colours.size()];
    auto write_path = [&](const Path2& p, const std::string& suffix) {
      const fs::path file = fig.data(fmt::format("_{}_{}", e, suffix));
      std::ofstream d(file);
      for (const sim::Vec2& q : p.points) d << q.x << ' ' << q.y << '\n';
      return file;
    };
    const fs::path agent = write_path(t.agent, "agent");
    const fs::path ball = write_path(t.ball, "ball");
    fig.gp << ", " << quoted(agent.string()) << " with lines lw 2 lc rgb '" << colour << "' title "
           << quoted(t.label) << " noenhanced";
    fig.gp << ", " << quoted(agent.string()) << " every ::0::0 with points pt 7 lc rgb '" << colour << "' notitle";
    fig.gp << ", " << quoted(ball.string()) << " with lines dt 2 lw 1.5 lc rgb '" << colour << "' notitle";
    if (!t.other.points.empty()) {
      const fs::path other = write_path(t.other, "other");
      fig.gp << ", " << quoted(other.string()) << " with lines dt 3 lw 2 lc rgb '" << colour << "' notitle";
      fig.gp << ", " << quoted(other.string()) << " every ::0::0 with points pt 6 ps 1.5 lc rgb '" << colour << "' notitle";
    }
  }
  fig.gp << "\n";
  return fig.draw();
}

fs::path plot_outcomes(const fs::path& dir, const std::string& stem, const std::string& title,
                       const OutcomeBars& bars) {
  Figure fig(dir, stem, 640, 360);
  {
    std::ofstream d(fig.data(""));
    d << "category learned handcoded\n";
    for (std::size_t i = 0; i < bars.categories.size(); ++i) {
      d << bars.categories[i] << ' ' << bars.learned[i] << ' ' << bars.handcoded[i] << '\n';
    }
  }
  fig.gp << "set title " << quoted(title) << " noenhanced\n"
         << "set style data histograms\nset style histogram clustered gap 1\n"
         << "set style fill solid 0.8 border -1\nset boxwidth 0.9\nset ylabel 'test episodes'\n"
         << "set yrange [0:*]\nset grid ytics\nset xtics noenhanced\nset key top right\n";
  fig.gp << "plot " << quoted(fig.data("").string())
         << " using 2:xtic(1) title 'learned' lc rgb '#1f77b4', '' using 3 title 'hand-coded' lc rgb '#d62728'\n";
  return fig.draw();
}

fs::path plot_success_rates(const fs::path& dir, const std::string& stem, const std::vector<SuccessBar>& bars) {
  Figure fig(dir, stem, 900, 460);
  {
    std::ofstream d(fig.data(""));
    d << "# index label learned lo hi handcoded lo hi untrained (percent)\n";
    for (std::size_t i = 0; i < bars.size(); ++i) {
      const SuccessBar& b = bars[i];
      d << i << ' ' << quoted(b.label) << ' ' << 100 * b.learned << ' ' << 100 * b.learned_lo << ' '
        << 100 * b.learned_hi << ' ' << 100 * b.handcoded << ' ' << 100 * b.handcoded_lo << ' '
        << 100 * b.handcoded_hi << ' ' << 100 * b.untrained << '\n';
    }
  }
  fig.gp << "set title 'Success rate on the test episodes (95% CI)'\n"
         << "set style fill solid 0.8 border -1\nset boxwidth 0.27\nset ylabel 'success rate (%)'\n"
         << "set yrange [0:105]\nset grid ytics\nset xtics rotate by -35 noenhanced font 'sans,9'\n"
         << fmt::format("set xrange [-0.6:{}]\n", static_cast<double>(bars.size()) - 0.4)
         << "set key outside top center horizontal\nset bmargin 9\n";
  const std::string d = quoted(fig.data("").string());
  fig.gp << "plot " << d << " using ($1-0.28):3 with boxes lc rgb '#1f77b4' title 'learned', "
         << d << " using ($1-0.28):3:4:5 with yerrorbars lc rgb 'black' pt 0 notitle, "
         << d << " using 1:6:xtic(2) with boxes lc rgb '#d62728' title 'hand-coded', "
         << d << " using 1:6:7:8 with yerrorbars lc rgb 'black' pt 0 notitle, "
         << d << " using ($1+0.28):9 with boxes lc rgb '#a0a0a0' title 'untrained (shaping look-ahead only)'\n";
  return fig.draw();
}

}  // namespace sslrl::app
