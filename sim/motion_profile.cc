#include "sim/motion_profile.h"

#include <algorithm>
#include <cmath>

#include <glog/logging.h>

namespace bridgenav::sim {

MotionProfile::MotionProfile(std::vector<MotionSegment> segments, double roll_per_lateral_accel)
    : segments_(std::move(segments)), roll_per_lateral_accel_(roll_per_lateral_accel) {
  CHECK(!segments_.empty()) << "a motion profile needs at least one segment";
  for (size_t i = 1; i < segments_.size(); ++i) {
    CHECK_NEAR(segments_[i].t_start_s,
               segments_[i - 1].t_start_s + segments_[i - 1].duration_s, 1e-9);
  }
}

double MotionProfile::duration_s() const {
  return segments_.back().t_start_s + segments_.back().duration_s;
}

double MotionProfile::distance_m() const {
  double d = 0.0;
  for (const MotionSegment& s : segments_) {
    d += 0.5 * (s.start_speed_mps + s.end_speed_mps) * s.duration_s;
  }
  return d;
}

Kinematics MotionProfile::Evaluate(double t_s) const {
  t_s = std::clamp(t_s, 0.0, duration_s());
  // Last segment starting at or before t (segments are sorted).
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                             [](double t, const MotionSegment& s) { return t < s.t_start_s; });
  const MotionSegment& s = *(it == segments_.begin() ? it : it - 1);
  const double u = std::clamp((t_s - s.t_start_s) / s.duration_s, 0.0, 1.0);
  const double su = SmoothStep(u), sdot = SmoothStepDot(u) / s.duration_s;
  Kinematics k;
  k.speed_mps = s.start_speed_mps + (s.end_speed_mps - s.start_speed_mps) * su;
  k.accel_mps2 = (s.end_speed_mps - s.start_speed_mps) * sdot;
  k.heading_rad = s.start_heading_rad + s.heading_change_rad * su;
  k.yaw_rate_radps = s.heading_change_rad * sdot;
  k.pitch_rad = s.start_pitch_rad + (s.end_pitch_rad - s.start_pitch_rad) * su;
  k.roll_rad = -roll_per_lateral_accel_ * k.speed_mps * k.yaw_rate_radps;
  return k;
}

MotionProfileBuilder::MotionProfileBuilder(double initial_heading_rad, double initial_speed_mps)
    : speed_(initial_speed_mps), heading_(initial_heading_rad) {
  CHECK_GE(initial_speed_mps, 0.0);
}

MotionProfileBuilder& MotionProfileBuilder::Add(const std::string& kind, double duration_s,
                                                double end_speed, double heading_change,
                                                double end_pitch) {
  CHECK_GT(duration_s, 0.0) << kind << ": duration must be > 0";
  CHECK_GE(end_speed, 0.0) << kind << ": speed must be >= 0";
  MotionSegment s;
  s.kind = kind;
  s.t_start_s = t_;
  s.duration_s = duration_s;
  s.start_speed_mps = speed_;
  s.end_speed_mps = end_speed;
  s.start_heading_rad = heading_;
  s.heading_change_rad = heading_change;
  s.start_pitch_rad = pitch_;
  s.end_pitch_rad = end_pitch;
  segments_.push_back(s);
  t_ += duration_s;
  distance_ += 0.5 * (speed_ + end_speed) * duration_s;  // smoothstep mean 1/2
  speed_ = end_speed;
  heading_ += heading_change;
  pitch_ = end_pitch;
  return *this;
}

MotionProfileBuilder& MotionProfileBuilder::Wait(double duration_s) {
  CHECK_EQ(speed_, 0.0) << "wait requires the vehicle to be stopped";
  return Add("wait", duration_s, 0.0, 0.0, pitch_);
}

MotionProfileBuilder& MotionProfileBuilder::Accelerate(double target_speed_mps,
                                                       double duration_s) {
  return Add("accelerate", duration_s, target_speed_mps, 0.0, pitch_);
}

MotionProfileBuilder& MotionProfileBuilder::Cruise(double duration_s) {
  return Add("cruise", duration_s, speed_, 0.0, pitch_);
}

MotionProfileBuilder& MotionProfileBuilder::CruiseDistance(double distance_m) {
  CHECK_GT(speed_, 0.0) << "cruise by distance needs a moving vehicle";
  return Cruise(distance_m / speed_);
}

MotionProfileBuilder& MotionProfileBuilder::TurnAtRate(double angle_rad,
                                                       double mean_yaw_rate_radps) {
  CHECK_GT(mean_yaw_rate_radps, 0.0);
  return Add("turn", std::abs(angle_rad) / mean_yaw_rate_radps, speed_, angle_rad, pitch_);
}

MotionProfileBuilder& MotionProfileBuilder::TurnRadius(double angle_rad, double radius_m) {
  CHECK_GT(speed_, 0.0) << "turn by radius needs a moving vehicle";
  CHECK_GT(radius_m, 0.0);
  return Add("turn", std::abs(angle_rad) * radius_m / speed_, speed_, angle_rad, pitch_);
}

MotionProfileBuilder& MotionProfileBuilder::Climb(double grade, double duration_s) {
  return Add("climb", duration_s, speed_, 0.0, std::atan(grade));
}

MotionProfile MotionProfileBuilder::Build(double roll_per_lateral_accel) const {
  return MotionProfile(segments_, roll_per_lateral_accel);
}

}  // namespace bridgenav::sim
