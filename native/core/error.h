// error.h - the native core reports failures by throwing tc::Error; the C API
// layer turns it into a status and a thread-local message. Nothing else
// crosses the ABI.
#pragma once

#include <cstdint>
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

}  // namespace tc
