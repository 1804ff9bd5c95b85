#pragma once
#include <Random123/philox.h>

#include <cmath>
#include <cstdint>
#include <numbers>

namespace edwards {

// Counter-based random numbers (Random123 Philox4x64-10): a draw is a pure function of
// (seed, step, grain, stream), so results do not depend on loop order, thread count or restarts,
// and a checkpoint needs no generator state beyond the step counter.
class counter_rng {
 public:
  explicit counter_rng(std::uint64_t seed = 0) : seed_(seed) {}
  [[nodiscard]] std::uint64_t seed() const { return seed_; }

  // The Philox block {step, grain, stream, block}: four random 64-bit words. Every draw below is
  // made of these (block 0 for uniform4 and normal4; 0, 1, ... for the ziggurat).
  [[nodiscard]] r123::Philox4x64::ctr_type words4(std::uint64_t step, std::uint64_t grain, std::uint64_t stream,
                                                  std::uint64_t block = 0) const {
    using gen = r123::Philox4x64;
    const gen::ctr_type ctr = {{step, grain, stream, block}};
    const gen::key_type key = {{seed_, 0x9e3779b97f4a7c15ULL}};
    return gen{}(ctr, key);
  }

  // Four independent uniforms in (0, 1).
  struct four { double u[4]; };
  [[nodiscard]] four uniform4(std::uint64_t step, std::uint64_t grain, std::uint64_t stream) const {
    const auto r = words4(step, grain, stream);
    four out{};
    for (int k = 0; k < 4; ++k) out.u[k] = to_open_unit(r.v[k]);
    return out;
  }

  // Standard normals by Box-Muller on the four uniforms: three of them used for a 3-vector.
  struct normals { double z[4]; };
  [[nodiscard]] normals normal4(std::uint64_t step, std::uint64_t grain, std::uint64_t stream) const {
    const four u = uniform4(step, grain, stream);
    normals n{};
    for (int k = 0; k < 4; k += 2) {
      const double rad = std::sqrt(-2.0 * std::log(u.u[k]));
      const double ang = 2.0 * std::numbers::pi * u.u[k + 1];
      n.z[k] = rad * std::cos(ang);
      n.z[k + 1] = rad * std::sin(ang);
    }
    return n;
  }

  // Three standard normals by the ziggurat (Boost.Random's normal_distribution), for the
  // Langevin thermostat, which draws 3 per grain every step: there Box-Muller's log and sincos
  // were about 40 % of an auxiliary-model step (perf, docs/performance.md). Still a pure function
  // of (seed, step, grain, stream): the words are Philox blocks {step, grain, stream, b}, b = 0,
  // 1, ... as the ziggurat asks (one block nearly always; a rejection takes a word more). Other
  // draws keep normal4, so their streams are those of the measured campaigns.
  struct normal_triple { double z[3]; };
  [[nodiscard]] normal_triple ziggurat_normal3(std::uint64_t step, std::uint64_t grain, std::uint64_t stream) const;

 private:
  static double to_open_unit(std::uint64_t x) {
    // 53 random bits, shifted by half a unit so 0 and 1 never occur.
    return (static_cast<double>(x >> 11) + 0.5) * 0x1.0p-53;
  }
  std::uint64_t seed_;
};

// Streams in use, so different consumers never draw the same numbers.
namespace rng_stream {
inline constexpr std::uint64_t packing = 1;
inline constexpr std::uint64_t langevin = 2;
inline constexpr std::uint64_t response_signs = 3;
inline constexpr std::uint64_t velocities = 4;
inline constexpr std::uint64_t trajectory_kick = 5;   // fdt: the velocities that decorrelate trajectory k >= 1
inline constexpr std::uint64_t trajectory_seed = 6;   // fdt: the sign seed of trajectory k >= 1
inline constexpr std::uint64_t axis_signs = 7;        // fdt: the sign seed of the z axis
}  // namespace rng_stream

// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix, for deriving
// independent seeds from (seed, index) pairs; the streams themselves come from counter_rng.
[[nodiscard]] constexpr std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31);
}

}  // namespace edwards
