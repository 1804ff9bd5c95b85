#include "edwards/core/rng.hpp"

#include <boost/random/normal_distribution.hpp>

namespace edwards {

namespace {

// The words of the blocks {step, grain, stream, b} for b = 0, 1, ..., one at a time: a uniform
// random bit generator for Boost's distributions that is a pure function of its key.
class philox_words {
 public:
  using result_type = std::uint64_t;
  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return ~result_type{0}; }

  philox_words(const counter_rng& rng, std::uint64_t step, std::uint64_t grain, std::uint64_t stream)
      : rng_(rng), step_(step), grain_(grain), stream_(stream) {}

  result_type operator()() {
    if (next_ == 4) {
      block_ = rng_.words4(step_, grain_, stream_, blocks_++);
      next_ = 0;
    }
    return block_.v[next_++];
  }

 private:
  const counter_rng& rng_;
  std::uint64_t step_, grain_, stream_, blocks_ = 0;
  r123::Philox4x64::ctr_type block_{};
  int next_ = 4;
};

}  // namespace

counter_rng::normal_triple counter_rng::ziggurat_normal3(std::uint64_t step, std::uint64_t grain,
                                                         std::uint64_t stream) const {
  philox_words words(*this, step, grain, stream);
  boost::random::normal_distribution<double> normal;  // stateless: no cached second value
  normal_triple out{};
  for (double& z : out.z) z = normal(words);
  return out;
}

}  // namespace edwards
