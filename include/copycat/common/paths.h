// Finding the package's data files (models, configs, shipped experts) without ROS.
#pragma once

#include <string>

namespace copycat {

// The package's data root: $COPYCAT_DATA_DIR if set, else the source tree the binary was
// built from, else the install share directory.
std::string DataRoot();

// DataRoot() + "/" + relative; throws InvalidArgument naming the path if it does not exist.
std::string FindDataFile(const std::string& relative);

bool FileExists(const std::string& path);

// This process's executable (/proc/self/exe, links resolved); throws InvalidArgument if it
// cannot be read.
std::string ExecutablePath();

// mkdir -p of `dir`, and of the directory part of `path`.
void MakeDirs(const std::string& dir);
void MakeParentDirs(const std::string& path);

// Fails now, not after hours of work, if `path` cannot be written: InvalidArgument naming
// `what` (e.g. "train: --out") and the reason (a directory; the system's error). Creates
// nothing that stays.
void CheckWritableFile(const std::string& path, const std::string& what);

// Writes `bytes` to `path` through `path`.<pid>.<n>.tmp and a rename, so a reader never sees a
// partial file. Throws InvalidArgument naming `what`, the path and the system's reason on
// failure, and then leaves no temporary file behind.
void WriteFileAtomic(const std::string& path, const std::string& bytes, const std::string& what = "file");

}  // namespace copycat
