#include "copycat/common/abi.h"

#include <Eigen/Core>

namespace copycat {

int LibraryEigenMaxAlignBytes() { return EIGEN_MAX_ALIGN_BYTES; }

}  // namespace copycat
