// One mapping from render's input errors to messages and exit codes, for both render modes.
#include "render_input_error.h"

#include <iostream>
#include <stdexcept>

#include "persontrack/exit_codes.h"
#include "persontrack/io/pcap_reader.h"
#include "persontrack/ouster/metadata.h"
#include "persontrack/sim/scenario.h"

namespace persontrack::cli {

int render_input_error(const std::exception_ptr& e) {
    auto say = [](const std::exception& x) {
        std::cerr << "persontrack render: " << x.what() << "\n";
    };
    try {
        std::rethrow_exception(e);
    } catch (const sim::ScenarioError& x) {
        say(x);
        return kExitDataErr;
    } catch (const ouster::MetadataError& x) {
        say(x);
        return kExitDataErr;
    } catch (const io::PcapError& x) {
        say(x);
        return kExitDataErr;
    } catch (const std::invalid_argument& x) {  // a file that is not there
        say(x);
        return kExitNoInput;
    } catch (const std::domain_error& x) {  // data the renderer cannot draw
        say(x);
        return kExitDataErr;
    }
}

}  // namespace persontrack::cli
