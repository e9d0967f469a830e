#include "kdpack_tools/command_line.hpp"

#include <cstdio>
#include <stdexcept>
#include <string>

namespace kdpack::tools {

std::optional<cxxopts::ParseResult> parse_command_line(cxxopts::Options& spec, int argc,
                                                       char** argv) {
    cxxopts::ParseResult result = [&] {
        try {
            return spec.parse(argc, argv);
        } catch (const cxxopts::exceptions::exception& e) {
            throw std::invalid_argument(e.what());
        }
    }();
    if (result.count("help") != 0) {
        std::printf("%s\n", spec.help().c_str());
        return std::nullopt;
    }
    if (!result.unmatched().empty())
        throw std::invalid_argument("unexpected argument '" + result.unmatched().front() + "'");
    return result;
}

} // namespace kdpack::tools
