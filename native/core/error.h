// error.h - the native core reports failures by throwing tc::Error; the C API
// layer turns it into a status and a thread-local message. Nothing else
// crosses the ABI.
#pragma once

#include <cstdint>
#include <exception>
#include <new>
#include <stdexcept>
#include <string>

#include "core/status.h"

namespace tc {

class Error : public std::runtime_error {
public:
    Error(Status status, const std::string& message) : std::runtime_error(message), status_(status) {}
    Status status() const { return status_; }

private:
    Status status_;
};

[[noreturn]] inline void fail(Status status, const std::string& message) { throw Error(status, message); }

// How a call ended: Status::ok, or the status and message of what it threw.
struct Outcome {
    Status status = Status::ok;
    std::string message;
};

// Runs f and says how it ended, every exception turned into a status: the
// one mapping of the C API's calls (api_guard.h) and of a batch's cloths.
template <class F>
Outcome outcome_of(F&& f) noexcept {
    try {
        f();
        return Outcome{};
    } catch (const Error& e) {
        return Outcome{e.status(), e.what()};
    } catch (const std::bad_alloc&) {
        return Outcome{Status::out_of_memory, "host memory ran out"};
    } catch (const std::exception& e) {
        return Outcome{Status::internal, std::string("internal error: ") + e.what()};
    } catch (...) {
        return Outcome{Status::internal, "internal error: unknown exception"};
    }
}

}  // namespace tc
