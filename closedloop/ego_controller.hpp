#pragma once
// The ego's controller in closed loop (issue #7, method.md section 10), pure
// logic without libsumo so that it is tested on hand-built situations.
//
// Every control step (0.1 s) the ego follows a nominal law: track the desired
// speed (a = gain x (v_des - v), within [-comfort_decel, max_accel]) and stop
// short of a red (or a yellow it can still stop for) signal at constant
// deceleration v^2 / 2d. Every tick (0.5 s) it rolls that law out over the
// horizon along its route lanes: the nominal plan. Warnings are computed
// against the nominal plan, before anything adjusts it. When the nominal plan
// overlaps some other vehicle's predicted future, the controller tries the
// constant accelerations of `accel_set` below the nominal one, then the
// emergency deceleration, and keeps the first whose plan is free of predicted
// conflicts (checked at planner.check_substeps points per tick, so that a car
// crossing between two ticks is not missed); when none is, the one whose first conflict comes latest (ties:
// the harder braking). The choice is an acceleration cap held until the next
// tick: the command is min(cap, nominal law) at every control step, so what
// the ego does is exactly the plan it checked. It never sees the truth.
#include <limits>
#include <span>
#include <vector>

#include "eval/warnings.hpp"
#include "predictor/types.hpp"
#include "closedloop/closed_loop_config.hpp"

namespace trajfuse::sim {

// The ego's route lanes ahead as one polyline starting at its centre.
class EgoPath {
 public:
  EgoPath() = default;
  explicit EgoPath(std::vector<Point2> points);
  // The point `s` metres along the path (before its start: the start; beyond
  // its end: extrapolated along the last segment) and the heading there.
  Point2 at(double s, double* heading = nullptr) const;
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  bool empty() const { return points_.size() < 2; }
  const std::vector<Point2>& points() const { return points_; }

 private:
  std::vector<Point2> points_;
  std::vector<double> arc_;
};

// The next traffic signal on the ego's route.
struct SignalAhead {
  bool present = false;
  double distance = 0.0;  // m from the ego's front to the stop line
  char state = 'G';       // SUMO's link state: r/R red, y/Y yellow, g/G green, o/O off, ...
};

struct EgoSituation {
  Point2 position = Point2::Zero();  // centre
  double heading = 0.0;              // radians CCW from +x
  double speed = 0.0;                // m/s
  double length = 4.5, width = 1.8;
  double speed_limit = 13.89;        // m/s of its current lane (used when desired_speed is 0)
  SignalAhead signal;
};

struct EgoDecision {
  double nominal_accel = 0.0;  // the nominal law now
  double accel_cap = std::numeric_limits<double>::infinity();  // held until the next tick
  double chosen_accel = 0.0;   // min(cap, nominal law) now
  int conflict_step = 0;       // first predicted conflict of the nominal plan over the others (0 = none)
  bool warning = false;        // that conflict is within warn_ttc
  bool signal_stop = false;    // the nominal law is stopping for a signal
  std::vector<Point2> nominal_plan;  // centre positions at ticks 1..horizon
  std::vector<Point2> chosen_plan;
};

class EgoController {
 public:
  EgoController(const PlannerConfig& planner, const WarningConfig& warnings, double tick, double control_step);

  // The nominal law's acceleration for speed `v` after `travelled` metres of
  // the plan (0 = now); `signal_stop` (may be null) tells whether the signal
  // constraint is the active one.
  double nominal_accel(double v, const EgoSituation& s, double travelled, bool* signal_stop = nullptr) const;
  // The commanded acceleration under `cap` now: min(cap, nominal law), and the
  // speed it commands for the coming control step (never below 0).
  double command_accel(const EgoSituation& s, double cap, bool* signal_stop = nullptr) const;
  double command_speed(double v, double accel) const;
  // Centre positions at ticks 1..horizon when the ego follows min(cap, law).
  std::vector<Point2> plan(const EgoSituation& s, const EgoPath& path, double cap) const;
  // One tick's decision against the others' predicted futures (each with
  // at least `horizon` steps; only the first `horizon` are used). Others whose
  // centre is behind the ego's rear are not planned against: braking cannot
  // make room for them.
  EgoDecision decide(const EgoSituation& s, const EgoPath& path, std::span<const FootprintPath> others) const;

  const PlannerConfig& planner() const { return p_; }

 private:
  // The first tick step 1..horizon at which the plan's footprint overlaps an
  // other's predicted one (0 = none), checked at `substeps` points per tick
  // (linear interpolation; a conflict between two ticks counts at the later).
  int first_conflict(const EgoSituation& s, const std::vector<Point2>& plan, std::span<const FootprintPath> others,
                     int substeps) const;

  PlannerConfig p_;
  WarningConfig w_;
  double tick_;
  double control_step_;
  int steps_per_tick_;
};

}  // namespace trajfuse::sim
