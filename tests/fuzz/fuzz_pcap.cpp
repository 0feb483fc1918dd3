// libFuzzer: arbitrary bytes as a pcap file through the reader and IPv4 reassembly.
#include <unistd.h>

#include <cstdio>
#include <string>

#include "persontrack/io/pcap_reader.h"

using namespace persontrack::io;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string path = "/tmp/fuzz_pcap_" + std::to_string(getpid()) + ".pcap";
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (!f) return 0;
    std::fwrite(data, 1, size, f);
    std::fclose(f);
    try {
        PcapReader r(path);
        UdpDatagram d;
        while (r.next(d)) {
        }
    } catch (const PcapError&) {
    }
    return 0;
}
