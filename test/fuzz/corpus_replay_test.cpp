// Every input in test/fuzz/corpus/<target>/ (the seeds and whatever fuzzing found and fixed)
// goes through its fuzz target again: a regression test that needs no libFuzzer.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "fuzz_targets.h"

namespace {

int Replay(const std::string& target, void (*fn)(const uint8_t*, size_t)) {
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(std::string(COPYCAT_SOURCE_DIR) + "/test/fuzz/corpus/" + target)) {
    std::ifstream in(f.path(), std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    SCOPED_TRACE(f.path().string());
    fn(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());  // must not crash or throw otherwise
    ++n;
  }
  return n;
}

#if defined(COPYCAT_FUZZ_BAG)
TEST(FuzzCorpus, BagInputsAreAcceptedOrRefusedCleanly) { EXPECT_GE(Replay("bag", &copycat::fuzz::Bag), 2); }
TEST(FuzzCorpus, RecordingInputsAreAcceptedOrRefusedCleanly) {
  EXPECT_GE(Replay("recording", &copycat::fuzz::RecordingBag), 3);
}
#elif defined(COPYCAT_FUZZ_HDF5)
TEST(FuzzCorpus, Hdf5InputsAreAcceptedOrRefusedCleanly) { EXPECT_GE(Replay("hdf5", &copycat::fuzz::Robomimic), 3); }
#else
TEST(FuzzCorpus, CheckpointInputsAreAcceptedOrRefusedCleanly) {
  EXPECT_GE(Replay("checkpoint", &copycat::fuzz::Checkpoint), 3);
}

TEST(FuzzCorpus, OptionsInputsAreAcceptedOrRefusedCleanly) {
  EXPECT_GE(Replay("options", &copycat::fuzz::Options), 3);
}
#endif

}  // namespace
