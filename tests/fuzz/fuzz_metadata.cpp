// libFuzzer: arbitrary text into the metadata parser; a parsed sensor must be self-consistent.
#include <algorithm>
#include <string>

#include "persontrack/ouster/metadata.h"
#include "persontrack/ouster/packet_format.h"
#include "persontrack/ouster/xyz_lut.h"

using namespace persontrack::ouster;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    try {
        const SensorInfo info =
            parse_metadata(std::string(reinterpret_cast<const char*>(data), size));
        if (int(info.beam_altitude_angles.size()) != info.pixels_per_column ||
            int(info.pixel_shift_by_row.size()) != info.pixels_per_column)
            __builtin_trap();
        make_packet_format(info);
        // The LUT of a few columns: the same per-beam math for every input, at a fuzzer's speed.
        SensorInfo narrow = info;
        narrow.columns_per_frame = std::min(narrow.columns_per_frame, 16);
        if (size_t(narrow.pixels_per_column) * size_t(std::max(narrow.columns_per_frame, 0)) <=
            (1u << 16))
            make_xyz_lut(narrow);
    } catch (const MetadataError&) {
    }
    return 0;
}
