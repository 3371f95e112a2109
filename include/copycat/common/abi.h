// What the library was compiled with that a translation unit linking it must agree on
// (cmake/copycat_imitation-extras.cmake exports the settings to other packages).
#pragma once

namespace copycat {

// EIGEN_MAX_ALIGN_BYTES as the library saw it.
int LibraryEigenMaxAlignBytes();

}  // namespace copycat
