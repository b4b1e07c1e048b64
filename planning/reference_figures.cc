#include "safedock/planning/reference_figures.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "safedock/common/atomic_file.h"
#include "safedock/common/gnuplot_figure.h"
#include "safedock/common/trajectories/quintic_spline.h"
#include "safedock/planning/scene.h"

namespace safedock {
namespace {

// Runs `script` with its output set to a temporary PNG, then renames that to `png`
// (a figure appears whole or not at all).
void Plot(const std::string& script, const std::string& png, const std::string& what) {
  const std::string tmp = png + ".tmp.png";
  RunGnuplot("set terminal pngcairo size 1100,800\nset output " + GnuplotQuote(tmp) + "\n" + script, what);
  std::filesystem::rename(tmp, png);
}

// The joint-reference and clearance figures of REF.csv (`csv`), beside it (`stem`).
void WritePlots(const std::string& csv, const std::string& stem) {
  std::string joints = "set datafile separator ','\nset key autotitle columnhead\nset multiplot layout 3,1 title "
                       "'Planned joint references'\nset grid\n";
  const char* rows[3][2] = {{"2:3:4", "q2_ref [rad]"}, {"5:6:7", "q2_ref_dot [rad/s]"}, {"8:9:10", "q2_ref_ddot [rad/s^2]"}};
  for (int r = 0; r < 3; ++r) {
    const int c0 = 2 + 3 * r;
    joints += std::string("set ylabel '") + rows[r][1] + "'\n" + (r == 2 ? "set xlabel 't [s]'\n" : "") + "plot ";
    for (int j = 0; j < 3; ++j) {
      joints += (j ? ", " : "") + GnuplotQuote(csv) + " using 1:" + std::to_string(c0 + j) + " with lines lw 2";
    }
    joints += "\n";
  }
  joints += "unset multiplot\n";
  Plot(joints, stem + "_joints.png", "the joint reference figure");
  const std::string clearance =
      "set datafile separator ','\nset grid\nset xlabel 't [s]'\nset ylabel '[m]'\nset title 'Clearance along the "
      "reference and the clearance the funnel tube needs (tightest pair)'\nplot " +
      GnuplotQuote(csv) + " using 1:11 with lines lw 2 title 'clearance (smallest distance)', '' using 1:12 with lines "
      "lw 2 dt 2 title 'needed by the tube', '' using 1:13 with lines lw 1 title 'slack of the tightest pair'\n";
  Plot(clearance, stem + "_clearance.png", "the clearance figure");
  const std::string tube =
      "set datafile separator ','\nset grid\nset xlabel 't [s]'\nset ylabel 'radius [m, rad]'\nset title 'Funnel "
      "radius 1/phi(t) and the largest radius the certificate accepts'\nplot " +
      GnuplotQuote(csv) + " using 1:14 with lines lw 2 title 'funnel radius', '' using 1:15 with lines lw 2 dt 2 "
      "title 'largest certifiable radius'\n";
  Plot(tube, stem + "_tube.png", "the tube figure");
}

// The edges of obstacle i as gnuplot line segments (x y z per point, a blank line
// after each edge): a box's 12 edges; a cylinder's two rims (24 segments each) and
// four generators.
std::string ObstacleEdges(const Scene& scene, int i) {
  Eigen::Vector3d c;
  Eigen::Matrix3d r;
  scene.ObstaclePose(i, &c, &r);
  const SceneObstacle& o = scene.obstacles[static_cast<size_t>(i)];
  std::ostringstream out;
  const auto point = [&](const Eigen::Vector3d& local) {
    const Eigen::Vector3d x = c + r * local;
    out << x[0] << " " << x[1] << " " << x[2] << "\n";
  };
  const auto segment = [&](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    point(a);
    point(b);
    out << "\n";
  };
  if (o.shape == SceneObstacle::Shape::kBox) {
    const Eigen::Vector3d h = 0.5 * o.size;
    for (int k = 0; k < 8; ++k) {
      for (int axis = 0; axis < 3; ++axis) {
        if (k & (1 << axis)) continue;  // each edge once: from the corner with that bit clear
        Eigen::Vector3d a((k & 1) ? h[0] : -h[0], (k & 2) ? h[1] : -h[1], (k & 4) ? h[2] : -h[2]);
        Eigen::Vector3d b = a;
        b[axis] = -a[axis];
        segment(a, b);
      }
    }
    return out.str();
  }
  const double pi = 3.14159265358979323846;
  for (double z : {-0.5 * o.length, 0.5 * o.length}) {
    for (int k = 0; k < 24; ++k) {
      const double a = 2 * pi * k / 24, b = 2 * pi * (k + 1) / 24;
      segment({o.radius * std::cos(a), o.radius * std::sin(a), z}, {o.radius * std::cos(b), o.radius * std::sin(b), z});
    }
  }
  for (int k = 0; k < 4; ++k) {
    const double a = pi * k / 2;
    const Eigen::Vector3d rim(o.radius * std::cos(a), o.radius * std::sin(a), 0.0);
    segment(rim + Eigen::Vector3d(0, 0, -0.5 * o.length), rim + Eigen::Vector3d(0, 0, 0.5 * o.length));
  }
  return out.str();
}

// The workspace figure: the tip's path in N, top view (x-y) and side view (x-z), with
// the tube envelope (circles of the certificate's bound on link 2's displacement
// every 0.5 s) and the obstacles' edges. Data files beside it, removed afterwards.
void PlotWorkspace(const ReferencePlan& plan, const CollisionWorld& world, const TubeBound bound,
                   const std::string& stem) {
  const TubeCertificate cert(world.scene().chaser);
  int link2 = 0;  // the pair of link 2 and the first obstacle: its displacement bound is the tip's envelope
  while (link2 + 1 < static_cast<int>(world.pairs().size()) && world.pairs()[link2].part != ChaserPart::kLink2) ++link2;
  std::ostringstream path;
  Eigen::VectorXd y(9), yd(9), ydd(9);
  const QuinticSpline& s = *plan.smoothing.spline;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;  // the figure's extent
  for (double t = s.start_time(); t <= s.end_time() + 1e-9; t += 0.05) {
    s.Evaluate(t, y, yd, ydd);
    const Eigen::Vector3d tip = world.dynamics().ForwardKinematics(Vector9d(y)).tip;
    const double envelope = cert.PairDisplacement(world, link2, Vector9d(y), plan.funnel.radius(t), bound);
    path << t << " " << tip[0] << " " << tip[1] << " " << tip[2] << " " << envelope << "\n";
    lo = lo.cwiseMin(tip - Eigen::Vector3d::Constant(envelope));
    hi = hi.cwiseMax(tip + Eigen::Vector3d::Constant(envelope));
  }
  std::string edges;
  for (int i = 0; i < static_cast<int>(world.scene().obstacles.size()); ++i) edges += ObstacleEdges(world.scene(), i);
  std::istringstream points(edges);
  for (Eigen::Vector3d x; points >> x[0] >> x[1] >> x[2];) {
    lo = lo.cwiseMin(x);
    hi = hi.cwiseMax(x);
  }
  const auto range = [&](const char* axis, int k) {
    return std::string("set ") + axis + "range [" + std::to_string(lo[k] - 0.1) + ":" + std::to_string(hi[k] + 0.1) + "]\n";
  };
  const std::string data = stem + "_workspace_path.dat", obstacles = stem + "_workspace_obstacles.dat";
  WriteFileAtomically(data, path.str());
  WriteFileAtomically(obstacles, edges);
  const std::string q = GnuplotQuote(data), qo = GnuplotQuote(obstacles);
  const auto view = [&](const char* title, const char* ylabel, int ycol) {
    const std::string y_axis = std::to_string(ycol);
    return std::string("set title '") + title + "'\nset xlabel 'x [m]'\nset ylabel '" + ylabel + "'\n" +
           range("x", 0) + range("y", ycol - 2) + "plot " + qo +
           " using 1:" + std::to_string(ycol - 1) + " with lines lc 'gray40' title 'obstacles', " + q +
           " every 10 using 2:" + y_axis + ":5 with circles lc 'orange' title "
           "'tube envelope (bound on link 2 displacement)', " + q + " using 2:" + y_axis +
           " with lines lw 2 lc 'blue' title 'tip path'\n";
  };
  Plot("set grid\nset size ratio -1\nset key outside right top\nset style fill transparent solid 0.15 noborder\n"
       "set multiplot layout 2,1 title 'Planned tip path, tube and obstacles (N)'\n" +
           view("top view", "y [m]", 3) + view("side view", "z [m]", 4) + "unset multiplot\n",
       stem + "_workspace.png", "the workspace figure");
  std::filesystem::remove(data);
  std::filesystem::remove(obstacles);
}

}  // namespace

void WriteReferencePlanFigures(const ReferencePlan& plan, const CollisionWorld& world, TubeBound bound,
                               const std::string& csv, const std::string& stem) {
  WritePlots(csv, stem);
  PlotWorkspace(plan, world, bound, stem);
}

}  // namespace safedock
