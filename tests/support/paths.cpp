// The only file built with the checkout's absolute paths, so every other test file compiles
// the same in any clone and ccache can share it between them.
#include "support/paths.h"

namespace pt_test {

std::filesystem::path shared_dir() { return PT_SHARED_DIR; }
std::filesystem::path source_dir() { return PT_SOURCE_DIR; }
std::filesystem::path binary_dir() { return PT_BINARY_DIR; }

std::string samples_missing() {
    if (std::filesystem::is_directory(samples_dir())) return "";
    return samples_dir().string() +
           " is absent: the real-capture checks need ../shared beside the checkout "
           "(or cmake -DPT_SHARED_DIR=DIR)";
}

}  // namespace pt_test
