// No heap allocation per IMU sample (issue 7): the global operator new of
// this test binary counts while a probe is active; propagating the filter
// through IMU samples between GNSS epochs (mechanization, covariance steps,
// second-order terms) and the GNSS updates themselves allocate nothing, for
// the EKF and the SOEKF with the 21-state turn-on augmentation.
#include <atomic>
#include <cstdlib>
#include <new>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.h"
#include "filters/ins_gnss_filter.h"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace bridgenav::filters {
namespace {

class AllocationProbe {
 public:
  AllocationProbe() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationProbe() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

std::vector<ImuSample> StationaryImu(const NavState<double>& x0, int n) {
  std::vector<ImuSample> imu(n);
  // Gravity up, Earth rate: a stationary IMU at 45 deg (the arithmetic does
  // not depend on the motion).
  for (int k = 0; k < n; ++k) {
    imu[k].t = 0.005 * (k + 1);
    imu[k].dt = 0.005;
    imu[k].dtheta = Eigen::Vector3d(0.0, 5.1e-5, 5.1e-5) * 0.005;
    imu[k].dvel = Eigen::Vector3d(0.0, 0.0, 9.806) * 0.005;
  }
  (void)x0;
  return imu;
}

void ExpectNoAllocation(bool second_order) {
  NavState<double> x0;
  x0.lla = Eigen::Vector3d(DegToRad(45.0), DegToRad(7.0), 100.0);
  const std::vector<ImuSample> imu = StationaryImu(x0, 2000);  // 10 s
  InsGnssFilterOptions o;
  for (int i = 0; i < 3; ++i) {
    o.noise.gyro[i].white_noise_density = 5e-4;
    o.noise.gyro[i].gm_sigma = 2e-4;
    o.noise.gyro[i].gm_beta_per_s = 1e-3;
    o.noise.accel[i].white_noise_density = 2e-3;
    o.noise.accel[i].gm_sigma = 1e-2;
    o.noise.accel[i].gm_beta_per_s = 1e-3;
  }
  o.noise.rate_hz = 200.0;
  o.second_order = second_order;
  o.lever_arm_b_m = Eigen::Vector3d(0.2, 1.0, 1.5);
  VectorImuSource src(imu);
  InsGnssFilter f(o, x0, ErrorStateMatrix::Identity() * 0.01, &src);
  std::vector<GnssSample> gnss(9);
  for (int s = 0; s < 9; ++s) {
    gnss[s].t = s + 1.0;
    gnss[s].lla = x0.lla;
    gnss[s].has_velocity = true;
    gnss[s].pos_std = Eigen::Vector3d(1.5, 1.5, 3.0);
    gnss[s].vel_std = Eigen::Vector3d::Constant(0.1);
  }
  ASSERT_TRUE(f.PropagateTo(0.5).value());  // warm-up outside the probe
  AllocationProbe probe;
  for (const GnssSample& g : gnss) {
    if (!f.PropagateTo(g.t).value()) break;
    f.Update(g);
  }
  const long allocations = probe.count();
  EXPECT_EQ(allocations, 0) << "over 1700 IMU samples and 9 updates";
  EXPECT_GT(f.stats().updates, 8);
}

TEST(AllocationTest, EkfAllocatesNothingPerImuSampleOrUpdate) { ExpectNoAllocation(false); }
TEST(AllocationTest, SoekfAllocatesNothingPerImuSampleOrUpdate) { ExpectNoAllocation(true); }

// The probe sees allocations (the test can fail).
TEST(AllocationTest, ProbeCountsAnAllocation) {
  AllocationProbe probe;
  std::vector<double>* v = new std::vector<double>(10);
  const long n = probe.count();
  delete v;
  EXPECT_GE(n, 2);
}

}  // namespace
}  // namespace bridgenav::filters
