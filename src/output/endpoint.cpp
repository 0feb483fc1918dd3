// HOST:PORT parsing shared by the TCP server, the UDP publisher and the config checks.
#include "persontrack/output/endpoint.h"

namespace persontrack::output {

bool split_host_port(const std::string& text, std::string& host, int& port) {
    std::string port_text;
    if (!text.empty() && text[0] == '[') {
        const auto close = text.find(']');
        if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':')
            return false;
        host = text.substr(1, close - 1);
        port_text = text.substr(close + 2);
    } else {
        const auto colon = text.rfind(':');
        if (colon == std::string::npos || text.find(':') != colon) return false;
        host = text.substr(0, colon);
        port_text = text.substr(colon + 1);
    }
    if (host.empty() || port_text.empty() || port_text.size() > 5) return false;
    for (char ch : port_text)
        if (ch < '0' || ch > '9') return false;
    port = std::stoi(port_text);
    return port <= 65535;
}

}  // namespace persontrack::output
