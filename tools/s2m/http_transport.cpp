#include "http_transport.hpp"

#include <httplib.h>

#include <chrono>
#include <cstdlib>
#include <exception>

namespace s2m::cli {

schedule::http_reply http_transport::operator()(const std::string& body) const {
    schedule::http_reply out;
    try {
        // "scheme://host:port" and the path prefix ("/v1") of the base URL.
        const auto scheme_end = base_url.find("://");
        const auto host_begin = scheme_end == std::string::npos ? 0 : scheme_end + 3;
        const auto path_begin = base_url.find('/', host_begin);
        const std::string origin = base_url.substr(0, path_begin);
        std::string path = path_begin == std::string::npos ? "" : base_url.substr(path_begin);
        while (!path.empty() && path.back() == '/') path.pop_back();
        path += "/chat/completions";

        httplib::Client client(origin);
        if (!client.is_valid()) {
            out.error = "cannot use the URL '" + origin + "'";
            return out;
        }
        const auto us = std::chrono::microseconds(static_cast<long long>(timeout_s * 1e6));
        client.set_connection_timeout(std::chrono::duration_cast<std::chrono::seconds>(us).count(),
                                      static_cast<time_t>(us.count() % 1000000));
        client.set_read_timeout(std::chrono::duration_cast<std::chrono::seconds>(us).count(),
                                static_cast<time_t>(us.count() % 1000000));
        client.set_write_timeout(std::chrono::duration_cast<std::chrono::seconds>(us).count(),
                                 static_cast<time_t>(us.count() % 1000000));
        httplib::Headers headers;
        if (const char* key = std::getenv("S2M_LLM_API_KEY"); key && *key)
            headers.emplace("Authorization", std::string("Bearer ") + key);
        const auto r = client.Post(path, headers, body, "application/json");
        if (!r) {
            out.error = httplib::to_string(r.error()) + " (" + origin + ")";
            if (r.error() == httplib::Error::Read || r.error() == httplib::Error::ConnectionTimeout)
                out.error += ", timeout " + std::to_string(timeout_s) + " s";
            return out;
        }
        out.status = r->status;
        out.body = r->body;
    } catch (const std::exception& e) {
        out.status = 0;
        out.error = e.what();
    }
    return out;
}

}  // namespace s2m::cli
