// The program's chat-completions transport: cpp-httplib (Debian's libcpp-httplib, with TLS), one POST
// to <base URL>/chat/completions with a connection, read and write timeout, the API key from the
// environment (S2M_LLM_API_KEY) as a bearer token. Never throws; errors name the host, never the key.
#pragma once

#include <s2m/schedule/llm_scheduler.hpp>

#include <string>

namespace s2m::cli {

struct http_transport {
    std::string base_url;     ///< e.g. http://127.0.0.1:8080/v1
    double timeout_s = 60.0;  ///< connection, read and write, each

    schedule::http_reply operator()(const std::string& body) const;
};

}  // namespace s2m::cli
