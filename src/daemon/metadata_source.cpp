// Metadata over HTTP (sensor_http.cpp: one request with a deadline), or from a file.
#include "persontrack/daemon/metadata_source.h"

#include <filesystem>

#include "persontrack/daemon/sensor_http.h"
#include "persontrack/ouster/metadata.h"

namespace persontrack::daemon {

std::string fetch_sensor_metadata(const std::string& host, double timeout_s, int port) {
    try {
        return http_get(SensorAddress{host, port}, "/api/v1/sensor/metadata", timeout_s);
    } catch (const SensorHttpError& e) {
        throw MetadataSourceError(e.what(), e.exit_code);
    }
}

ouster::SensorInfo obtain_metadata(const SensorConfig& sensor, std::string& from) {
    std::string http_error;
    if (!sensor.host.empty()) {
        const SensorAddress a = parse_sensor_address(sensor.host);
        const std::string url = "http://" + sensor.host + "/api/v1/sensor/metadata";
        int code = kExitIoErr;
        try {
            const std::string text = fetch_sensor_metadata(a.host, sensor.http_timeout_s, a.port);
            code = kExitDataErr;  // the sensor answered; what it sent must parse
            from = url;
            return ouster::parse_metadata(text);
        } catch (const MetadataSourceError& e) {
            http_error = e.what();
        } catch (const std::exception& e) {
            http_error = url + ": " + e.what();
        }
        if (!std::filesystem::exists(sensor.metadata))
            throw MetadataSourceError(http_error + " (and no file " + sensor.metadata + ")", code);
    }
    try {
        from = sensor.metadata + (http_error.empty() ? "" : " (sensor: " + http_error + ")");
        return ouster::load_metadata(sensor.metadata);
    } catch (const std::exception& e) {
        throw MetadataSourceError(e.what());
    }
}

}  // namespace persontrack::daemon
