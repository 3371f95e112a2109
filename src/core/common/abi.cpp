#include "copycat/common/abi.h"

#include <Eigen/Core>

namespace copycat {

int LibraryEigenMaxAlignBytes() { return EIGEN_MAX_ALIGN_BYTES; }
long LibraryEigenStackAllocationLimit() { return EIGEN_STACK_ALLOCATION_LIMIT; }

}  // namespace copycat
