#ifndef NCSFM_RANSAC_SAMPLER_H_
#define NCSFM_RANSAC_SAMPLER_H_

#include <cstdint>
#include <vector>

#include "ncsfm/util/random.h"

namespace ncsfm {

// Draws samples of distinct indices in [0, n) uniformly, deterministically from its seed.
class UniformSampler {
 public:
  UniformSampler(int num_data, uint64_t seed) : num_data_(num_data), rng_(seed) {}
  // *sample gets `size` distinct indices (size <= num_data).
  void Sample(int size, std::vector<int>* sample);

 private:
  int num_data_;
  Random rng_;
};

}  // namespace ncsfm

#endif  // NCSFM_RANSAC_SAMPLER_H_
