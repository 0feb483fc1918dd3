// The track stream appended to a JSON Lines file, rotated by size (PATH -> PATH.1 -> ...).
#pragma once

#include <cstdint>
#include <cstdio>
#include <string>

namespace persontrack::output {

struct FileSinkOptions {
    std::string path;
    uint64_t max_bytes = 0;  // 0: never rotate
    int keep = 3;            // PATH.1 .. PATH.keep
    std::string header;      // first line of each file opened (at start, after each rotation)
};

class FileSink {
public:
    // Throws std::runtime_error "PATH: reason" when the file cannot be opened.
    explicit FileSink(const FileSinkOptions& options);
    ~FileSink();
    FileSink(const FileSink&) = delete;
    FileSink& operator=(const FileSink&) = delete;

    // Appends line + newline; rotates first when it would grow past max_bytes. Write errors are
    // counted (the daemon keeps running on a full disk) and reported by the return value.
    bool write(const std::string& line);
    void flush();
    // A new header (VERSION after a sensor restart or reload): written now, and first in each
    // later file. The same header again writes nothing.
    void set_header(const std::string& line);
    uint64_t size() const { return size_; }
    uint64_t rotations() const { return rotations_; }
    uint64_t errors() const { return errors_; }

private:
    void open();
    void rotate();
    bool put(const std::string& line);  // line + newline, counted
    FileSinkOptions options_;
    std::FILE* file_ = nullptr;
    uint64_t size_ = 0;
    uint64_t rotations_ = 0;
    uint64_t errors_ = 0;
};

}  // namespace persontrack::output
