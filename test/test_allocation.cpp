// The core's step must not allocate: count every malloc family call made
// while steps run, through glibc's own allocator underneath.
#include <gtest/gtest.h>

#include <cstddef>
#include <cstring>

#include "nasmc/controller.h"
#include "nasmc/plant.h"
#include "nasmc/trajectory.h"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

extern "C" void* malloc(std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t m) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, m);
}
extern "C" void* realloc(void* p, std::size_t n) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

namespace {

constexpr int kSteps = 2000;
constexpr double kT0 = 0.1;

long allocations_during_run(nasmc_controller_type type) {
  nasmc_settings s;
  nasmc_settings_default(&s);
  s.type = type;
  nasmc_controller c;
  EXPECT_EQ(nasmc_controller_init(&c, &s, nullptr), NASMC_OK);
  nasmc_plant_settings ps;
  nasmc_plant_settings_default(&ps);
  ps.speed_noise_std[0] = 0.002;
  ps.slip_std = 0.0005;
  nasmc_plant p;
  EXPECT_EQ(nasmc_plant_init(&p, &ps, nullptr, 0), 0);
  nasmc_trajectory tr;
  nasmc_trajectory_default(&tr);

  g_allocations = 0;
  g_counting = true;
  for (int k = 0; k < kSteps; ++k) {
    nasmc_odometry od;
    nasmc_plant_measure(&p, &od);
    nasmc_input in;
    nasmc_input_fill(&in, od.pose, od.speed, &tr, k * kT0, kT0);
    nasmc_output out;
    nasmc_controller_step(&c, &in, &out);
    nasmc_plant_step(&p, out.u);
  }
  g_counting = false;
  return g_allocations;
}

TEST(Allocation, HookSeesAnAllocation) {
  // The hook itself must work, or the zero counts below mean nothing.
  g_allocations = 0;
  g_counting = true;
  void* volatile p = malloc(16);
  g_counting = false;
  free(p);
  EXPECT_EQ(g_allocations, 1);
}

TEST(Allocation, NoControllerStepAllocates) {
  for (int t = 0; t < NASMC_CONTROLLER_TYPE_COUNT; ++t) {
    const auto type = static_cast<nasmc_controller_type>(t);
    EXPECT_EQ(allocations_during_run(type), 0) << nasmc_controller_type_name(type);
  }
}

}  // namespace
