// The one instantiation of the singular value decompositions declared extern in dense_decompositions.h (split into
// three files so that a parallel build compiles them side by side).
#include "ncsfm/util/dense_decompositions.h"

#define NCSFM_INSTANTIATE_DECOMPOSITION(...) template class __VA_ARGS__;

NCSFM_DENSE_SVD_TYPES(NCSFM_INSTANTIATE_DECOMPOSITION)
