// Vehicle motion profile built from segments (accelerate, cruise, turn by an
// angle at a rate or a radius, stop, wait, climb), evaluated as continuous
// speed, heading, road grade (pitch) and roll. Every change inside a segment
// follows the C1 smoothstep s(u) = 3u^2 - 2u^3, u = (t - t_start) / T, so
// speed, heading and pitch are continuous with continuous rates, and the
// ideal IMU obtained by inverse mechanization has no steps in the specific
// force or the angular rate at segment boundaries other than jerk.
//
// The vehicle obeys the non-holonomic constraint: v_b = [0, speed, 0] (RFU),
// v_n = C_nb v_b. Roll follows the lateral acceleration a_y = speed * yaw
// rate: roll = -k_roll * a_y (the body leans out of the turn; positive roll is
// right side down, conventions.h), with k_roll in rad per m/s^2.
#ifndef BRIDGENAV_SIM_MOTION_PROFILE_H_
#define BRIDGENAV_SIM_MOTION_PROFILE_H_

#include <string>
#include <vector>

namespace bridgenav::sim {

// The smoothstep s(u) = 3u^2 - 2u^3 on u in [0, 1] and its derivative ds/du.
inline double SmoothStep(double u) { return u * u * (3.0 - 2.0 * u); }
inline double SmoothStepDot(double u) { return 6.0 * u * (1.0 - u); }

// One segment: over duration_s the speed goes smoothly from its start value
// to end_speed_mps, the heading changes by heading_change_rad (clockwise
// positive) and the pitch goes to end_pitch_rad.
struct MotionSegment {
  std::string kind;  // "wait", "accelerate", "cruise", "turn", "climb" (for logs)
  double t_start_s = 0.0;  // relative to the profile start
  double duration_s = 0.0;
  double start_speed_mps = 0.0, end_speed_mps = 0.0;
  double start_heading_rad = 0.0, heading_change_rad = 0.0;
  double start_pitch_rad = 0.0, end_pitch_rad = 0.0;
};

// Kinematic state at one instant.
struct Kinematics {
  double speed_mps = 0.0;
  double accel_mps2 = 0.0;     // d speed / dt
  double heading_rad = 0.0;    // clockwise from north
  double yaw_rate_radps = 0.0; // d heading / dt
  double pitch_rad = 0.0;
  double roll_rad = 0.0;
};

class MotionProfile {
 public:
  MotionProfile(std::vector<MotionSegment> segments, double roll_per_lateral_accel);
  // t_s relative to the start, clamped to [0, duration_s()].
  Kinematics Evaluate(double t_s) const;
  double duration_s() const;
  // Travelled distance (exact: the smoothstep has mean 1/2) [m].
  double distance_m() const;
  const std::vector<MotionSegment>& segments() const { return segments_; }
  double roll_per_lateral_accel() const { return roll_per_lateral_accel_; }

 private:
  std::vector<MotionSegment> segments_;
  double roll_per_lateral_accel_;
};

// Appends segments while tracking the current speed, heading and pitch.
// Arguments are programmer input (scenario definitions): violations CHECK.
class MotionProfileBuilder {
 public:
  explicit MotionProfileBuilder(double initial_heading_rad, double initial_speed_mps = 0.0);

  MotionProfileBuilder& Wait(double duration_s);
  // Smooth speed change to target_speed_mps over duration_s.
  MotionProfileBuilder& Accelerate(double target_speed_mps, double duration_s);
  MotionProfileBuilder& Stop(double duration_s) { return Accelerate(0.0, duration_s); }
  MotionProfileBuilder& Cruise(double duration_s);
  MotionProfileBuilder& CruiseDistance(double distance_m);
  // Heading change by angle_rad (clockwise positive) at the given mean yaw
  // rate (peak = 1.5 x mean), constant speed.
  MotionProfileBuilder& TurnAtRate(double angle_rad, double mean_yaw_rate_radps);
  // Same, with the duration from the arc length |angle| * radius at the
  // current speed (which must be > 0).
  MotionProfileBuilder& TurnRadius(double angle_rad, double radius_m);
  // Road grade (rise over run) reached smoothly over duration_s, constant speed.
  MotionProfileBuilder& Climb(double grade, double duration_s);

  MotionProfile Build(double roll_per_lateral_accel) const;
  double speed_mps() const { return speed_; }
  double time_s() const { return t_; }
  double distance_m() const { return distance_; }

 private:
  MotionProfileBuilder& Add(const std::string& kind, double duration_s, double end_speed,
                            double heading_change, double end_pitch);
  std::vector<MotionSegment> segments_;
  double t_ = 0.0, distance_ = 0.0, speed_, heading_, pitch_ = 0.0;
};

}  // namespace bridgenav::sim

#endif  // BRIDGENAV_SIM_MOTION_PROFILE_H_
