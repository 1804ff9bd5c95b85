#include "edwards/core/rng.hpp"

#include <array>
#include <boost/random/normal_distribution.hpp>

namespace edwards {

namespace {

// The 64-bit words of the Philox blocks {step, grain, stream, b} for b = 0, 1, ..., one at a time:
// a uniform random bit generator for Boost's distributions that is a pure function of its key.
class philox_words {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }

  philox_words(std::uint64_t seed, std::uint64_t step, std::uint64_t grain, std::uint64_t stream)
      : ctr_{{step, grain, stream, 0}}, key_{{seed, 0x9e3779b97f4a7c15ULL}} {}

  result_type operator()() {
    if (next_ == 4) {
      block_ = r123::Philox4x64{}(ctr_, key_);
      ++ctr_.v[3];
      next_ = 0;
    }
    return block_.v[next_++];
  }

 private:
  r123::Philox4x64::ctr_type ctr_;
  r123::Philox4x64::key_type key_;
  r123::Philox4x64::ctr_type block_{};
  int next_ = 4;
};

}  // namespace

counter_rng::normal_triple counter_rng::ziggurat_normal3(std::uint64_t step, std::uint64_t grain,
                                                         std::uint64_t stream) const {
  philox_words words(seed_, step, grain, stream);
  boost::random::normal_distribution<double> normal;  // stateless: no cached second value
  normal_triple out{};
  for (double& z : out.z) z = normal(words);
  return out;
}

}  // namespace edwards
