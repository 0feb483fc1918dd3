// JSONL file output with size rotation; renames keep readers of PATH.N consistent.
#include "persontrack/output/file_sink.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace persontrack::output {
namespace fs = std::filesystem;

FileSink::FileSink(const FileSinkOptions& options) : options_(options) { open(); }

FileSink::~FileSink() {
    if (file_) std::fclose(file_);
}

void FileSink::open() {
    file_ = std::fopen(options_.path.c_str(), "ab");
    if (!file_) throw std::runtime_error(options_.path + ": " + std::strerror(errno));
    std::error_code ec;
    const auto n = fs::file_size(options_.path, ec);
    size_ = ec ? 0 : n;
    if (!options_.header.empty()) put(options_.header);  // readers learn the format first
}

void FileSink::rotate() {
    std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    const auto name = [&](int i) { return options_.path + "." + std::to_string(i); };
    fs::remove(name(options_.keep), ec);
    for (int i = options_.keep - 1; i >= 1; --i)
        if (fs::exists(name(i), ec)) fs::rename(name(i), name(i + 1), ec);
    fs::rename(options_.path, name(1), ec);
    ++rotations_;
    open();
}

bool FileSink::put(const std::string& line) {
    if (!file_ || std::fwrite(line.data(), 1, line.size(), file_) != line.size() ||
        std::fputc('\n', file_) == EOF) {
        ++errors_;
        return false;
    }
    size_ += line.size() + 1;
    return true;
}

bool FileSink::write(const std::string& line) {
    const uint64_t n = line.size() + 1;
    // A file holding only its header takes the line even past max_bytes (no endless rotation).
    const uint64_t header = options_.header.empty() ? 0 : options_.header.size() + 1;
    if (options_.max_bytes > 0 && size_ > header && size_ + n > options_.max_bytes) {
        try {
            rotate();
        } catch (const std::runtime_error&) {
            ++errors_;
            return false;
        }
    }
    return put(line);
}

void FileSink::set_header(const std::string& line) {
    if (line == options_.header) return;
    options_.header = line;
    if (!line.empty()) put(line);
}

void FileSink::flush() {
    if (file_ && std::fflush(file_) != 0) ++errors_;
}

}  // namespace persontrack::output
