// The one instantiation of the eigensolvers declared extern in dense_decompositions.h (split into
// three files so that a parallel build compiles them side by side).
#include "ncsfm/util/dense_decompositions.h"

#define NCSFM_INSTANTIATE_EIGEN_SOLVER(type, input) \
  template class type;                         \
  template type& type::compute<input>(const Eigen::EigenBase<input>&, int);

NCSFM_DENSE_EIGEN_TYPES(NCSFM_INSTANTIATE_EIGEN_SOLVER)
