#include "ncsfm/ransac/sampler.h"

#include <algorithm>

#include <glog/logging.h>

namespace ncsfm {

void UniformSampler::Sample(int size, std::vector<int>* sample) {
  CHECK_LE(size, num_data_);
  sample->clear();
  // Rejection of repeats: sizes are small (<= 20) against n, so this is O(size^2) and cheap.
  while (static_cast<int>(sample->size()) < size) {
    const int i = static_cast<int>(rng_.UniformInt(static_cast<uint64_t>(num_data_)));
    if (std::find(sample->begin(), sample->end(), i) == sample->end()) sample->push_back(i);
  }
}

}  // namespace ncsfm
