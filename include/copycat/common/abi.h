// What the library was compiled with that a translation unit linking it must agree on
// (cmake/copycat_imitation-extras.cmake exports the settings to other packages).
#pragma once

namespace copycat {

// EIGEN_MAX_ALIGN_BYTES and EIGEN_STACK_ALLOCATION_LIMIT as the library saw them.
int LibraryEigenMaxAlignBytes();
long LibraryEigenStackAllocationLimit();

}  // namespace copycat
