#include "eval/warnings.hpp"

#include <cmath>

#include "predictor/config_reader.hpp"
#include "predictor/errors.hpp"

namespace trajfuse {

void WarningConfig::validate(const std::string& where) const {
  auto bad = [&](const std::string& key, const std::string& what) {
    throw InputError(where + ": key 'warnings." + key + "' " + what);
  };
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(footprint_margin >= 0) || !finite(footprint_margin)) bad("footprint_margin", "must be >= 0");
  if (!(warn_ttc > 0) || !finite(warn_ttc)) bad("warn_ttc", "must be positive");
  if (!(radius > 0) || !finite(radius)) bad("radius", "must be positive");
  if (!(ego_length > 0) || !finite(ego_length)) bad("ego_length", "must be positive");
  if (!(ego_width > 0) || !finite(ego_width)) bad("ego_width", "must be positive");
  if (!(min_heading_step >= 0) || !finite(min_heading_step)) bad("min_heading_step", "must be >= 0");
  if (!(other_length > 0) || !finite(other_length)) bad("other_length", "must be positive");
  if (!(other_width > 0) || !finite(other_width)) bad("other_width", "must be positive");
  if (!(lead_time_bin >= 0) || !finite(lead_time_bin)) bad("lead_time_bin", "must be >= 0 (0 = the tick spacing)");
}

void read_warning_config(YamlMap& m, WarningConfig& c) {
  m.read("footprint_margin", c.footprint_margin);
  m.read("warn_ttc", c.warn_ttc);
  m.read("radius", c.radius);
  m.read("ego_length", c.ego_length);
  m.read("ego_width", c.ego_width);
  m.read("min_heading_step", c.min_heading_step);
  m.read("other_length", c.other_length);
  m.read("other_width", c.other_width);
  m.read("lead_time_bin", c.lead_time_bin);
  m.finish();
  c.validate(m.file());
}

nlohmann::ordered_json warning_config_to_json(const WarningConfig& c) {
  return {{"footprint_margin", c.footprint_margin}, {"warn_ttc", c.warn_ttc},
          {"radius", c.radius},                     {"ego_length", c.ego_length},
          {"ego_width", c.ego_width},               {"min_heading_step", c.min_heading_step},
          {"other_length", c.other_length},         {"other_width", c.other_width},
          {"lead_time_bin", c.lead_time_bin}};
}

namespace {

// A box with its axis as a unit vector: the hot loop never needs the angle.
struct AxisBox {
  Point2 centre;
  Point2 axis;  // unit vector along the length
  double half_length, half_width;
};

bool axis_boxes_overlap(const AxisBox& a, const AxisBox& b) {
  const Point2 d = b.centre - a.centre;
  // Bounding circles first: most pairs are far apart.
  const double ra = std::hypot(a.half_length, a.half_width), rb = std::hypot(b.half_length, b.half_width);
  if (d.squaredNorm() > (ra + rb) * (ra + rb)) return false;
  const Point2 &au = a.axis, &bu = b.axis;
  const Point2 av(-au.y(), au.x()), bv(-bu.y(), bu.x());
  // Separated iff some edge normal of either box separates the projections.
  auto separates = [&](const Point2& n) {
    const double pa = a.half_length * std::abs(au.dot(n)) + a.half_width * std::abs(av.dot(n));
    const double pb = b.half_length * std::abs(bu.dot(n)) + b.half_width * std::abs(bv.dot(n));
    return std::abs(d.dot(n)) > pa + pb;
  };
  return !(separates(au) || separates(av) || separates(bu) || separates(bv));
}

Point2 unit(double heading) { return {std::cos(heading), std::sin(heading)}; }

// Walks the footprint directions of a path step by step without storing them
// (method.md 10): along the step's displacement, else the previous direction.
class HeadingWalker {
 public:
  HeadingWalker(const FootprintPath& p, double min_step)
      : p_(p), min_step_(min_step), axis_(unit(p.heading_now)) {}
  // Unit direction of step k (1-based); must be called for k = 1, 2, ... in order.
  const Point2& step(int k) {
    const Point2& prev = k == 1 ? p_.now : p_.steps[static_cast<std::size_t>(k - 2)];
    const Point2 d = p_.steps[static_cast<std::size_t>(k - 1)] - prev;
    const double len = d.norm();
    // A zero displacement has no direction even with min_heading_step = 0.
    if (len >= min_step_ && len > 0) axis_ = d / len;
    return axis_;
  }

 private:
  const FootprintPath& p_;
  double min_step_;
  Point2 axis_;
};

}  // namespace

bool boxes_overlap(const OrientedBox& a, const OrientedBox& b) {
  return axis_boxes_overlap({a.centre, unit(a.heading), a.half_length, a.half_width},
                            {b.centre, unit(b.heading), b.half_length, b.half_width});
}

void footprint_headings(const FootprintPath& p, double min_heading_step, std::vector<double>& out) {
  out.resize(p.steps.size());
  HeadingWalker w(p, min_heading_step);
  double last = p.heading_now;
  Point2 last_axis = unit(p.heading_now);
  for (std::size_t k = 0; k < p.steps.size(); ++k) {
    const Point2& axis = w.step(static_cast<int>(k + 1));
    // Report the exact input angle while the direction has not changed.
    if (axis != last_axis) last = std::atan2(axis.y(), axis.x());
    last_axis = axis;
    out[k] = last;
  }
}

int first_conflict_step(const FootprintPath& ego, const FootprintPath& other, double margin,
                        double min_heading_step) {
  if (ego.steps.size() != other.steps.size()) {
    throw InputError("first_conflict_step: ego has " + std::to_string(ego.steps.size()) +
                     " future steps, the other " + std::to_string(other.steps.size()));
  }
  HeadingWalker we(ego, min_heading_step), wo(other, min_heading_step);
  AxisBox a{Point2::Zero(), Point2::UnitX(), ego.length / 2 + margin, ego.width / 2 + margin};
  AxisBox b{Point2::Zero(), Point2::UnitX(), other.length / 2 + margin, other.width / 2 + margin};
  const int T = static_cast<int>(ego.steps.size());
  for (int k = 1; k <= T; ++k) {
    a.centre = ego.steps[static_cast<std::size_t>(k - 1)];
    b.centre = other.steps[static_cast<std::size_t>(k - 1)];
    a.axis = we.step(k);
    b.axis = wo.step(k);
    if (axis_boxes_overlap(a, b)) return k;
  }
  return 0;
}

int first_conflict_step(const FootprintPath& ego, const FootprintPath& other, const WarningConfig& c) {
  return first_conflict_step(ego, other, c.footprint_margin, c.min_heading_step);
}

bool is_warning(int predicted_step, double dt, const WarningConfig& c) {
  return predicted_step > 0 && dt * predicted_step <= c.warn_ttc + 1e-9;
}

}  // namespace trajfuse
